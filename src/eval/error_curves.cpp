#include "touchtrack/eval/error_curves.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

double AngleBetweenDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / 3.14159265358979323846;
}

double Value(const ErrorSample& sample, ErrorVariable variable) {
  return variable == ErrorVariable::kDistance ? sample.distance : sample.angular_speed_rad_s;
}

}  // namespace

std::vector<ErrorSample> ErrorSamples(const std::vector<double>& timestamps_s, const std::vector<Eigen::Isometry3d>& estimate,
                                      const std::vector<Eigen::Isometry3d>& truth,
                                      const Eigen::Isometry3d& camera_T_truth_frame) {
  if (estimate.size() != truth.size() || timestamps_s.size() != truth.size()) {
    throw Error("error curves: " + std::to_string(estimate.size()) + " estimates, " + std::to_string(truth.size()) +
                " truth poses and " + std::to_string(timestamps_s.size()) + " timestamps; expected as many of each");
  }
  const std::size_t n = truth.size();
  std::vector<Eigen::Vector3d> towards(n);  // camera → object, camera frame
  for (std::size_t i = 0; i < n; ++i) towards[i] = camera_T_truth_frame * truth[i].translation();
  std::vector<ErrorSample> samples(n);
  for (std::size_t i = 0; i < n; ++i) {
    ErrorSample& s = samples[i];
    s.timestamp_s = timestamps_s[i];
    s.distance = towards[i].norm();
    // A central difference where both neighbours exist.
    const std::size_t before = i > 0 ? i - 1 : i;
    const std::size_t after = i + 1 < n ? i + 1 : i;
    const double dt_s = timestamps_s[after] - timestamps_s[before];
    s.angular_speed_rad_s = dt_s > 0.0 ? AngleBetweenDeg(towards[before], towards[after]) * 3.14159265358979323846 / 180.0 / dt_s : 0.0;
    s.position_error = estimate[i].translation() - truth[i].translation();
    s.angle_deg = Eigen::AngleAxisd(estimate[i].linear().transpose() * truth[i].linear()).angle() * 180.0 / 3.14159265358979323846;
  }
  return samples;
}

std::vector<ErrorBin> BinErrors(const std::vector<ErrorSample>& samples, ErrorVariable variable, int n_bins) {
  if (n_bins < 1) throw Error("error curves: " + std::to_string(n_bins) + " bins; expected at least 1");
  double low = std::numeric_limits<double>::infinity();
  double high = -std::numeric_limits<double>::infinity();
  for (const ErrorSample& s : samples) {
    low = std::min(low, Value(s, variable));
    high = std::max(high, Value(s, variable));
  }
  if (samples.empty()) return {};
  const double width = high > low ? (high - low) / n_bins : 1.0;
  std::vector<ErrorBin> bins(static_cast<std::size_t>(n_bins));
  for (std::size_t b = 0; b < bins.size(); ++b) {
    bins[b].low = low + width * static_cast<double>(b);
    bins[b].high = low + width * static_cast<double>(b + 1);
  }
  for (const ErrorSample& s : samples) {
    const auto b = std::min(bins.size() - 1, static_cast<std::size_t>((Value(s, variable) - low) / width));
    ErrorBin& bin = bins[b];
    ++bin.n;
    for (int k = 0; k < 3; ++k) bin.mean_abs_axis[static_cast<std::size_t>(k)] += std::abs(s.position_error[k]);
    bin.mean_abs_distance += s.position_error.norm();
    bin.mean_angle_deg += s.angle_deg;
  }
  for (ErrorBin& bin : bins) {
    if (bin.n == 0) continue;
    const auto n = static_cast<double>(bin.n);
    for (double& v : bin.mean_abs_axis) v /= n;
    bin.mean_abs_distance /= n;
    bin.mean_angle_deg /= n;
  }
  return bins;
}

}  // namespace touchtrack
