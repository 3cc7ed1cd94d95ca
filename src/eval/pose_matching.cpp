#include "touchtrack/eval/pose_matching.h"

#include <algorithm>
#include <cmath>

namespace touchtrack {

MatchedPoses MatchByTime(const std::vector<TimedPose>& estimate, const std::vector<TimedPose>& truth, double max_gap_s) {
  MatchedPoses matched;
  std::vector<bool> used(estimate.size(), false);
  std::size_t cursor = 0;  // first estimate not before the previous truth sample's window
  for (const TimedPose& sample : truth) {
    while (cursor < estimate.size() && estimate[cursor].timestamp_s < sample.timestamp_s - max_gap_s) ++cursor;
    std::size_t best = estimate.size();
    double best_gap = max_gap_s;
    for (std::size_t i = cursor; i < estimate.size() && estimate[i].timestamp_s <= sample.timestamp_s + max_gap_s; ++i) {
      const double gap = std::abs(estimate[i].timestamp_s - sample.timestamp_s);
      if (!used[i] && gap <= best_gap) {
        best_gap = gap;
        best = i;
      }
    }
    if (best == estimate.size()) {
      ++matched.n_truth_without_estimate;
      continue;
    }
    used[best] = true;
    matched.timestamps_s.push_back(sample.timestamp_s);
    matched.estimate.push_back(estimate[best].pose);
    matched.truth.push_back(sample.pose);
  }
  matched.n_estimate_unused = static_cast<std::size_t>(std::count(used.begin(), used.end(), false));
  return matched;
}

}  // namespace touchtrack
