// Streaming reader of a TUM RGB-D folder (vision.in.tum.de/data/datasets/rgbd-dataset/file_formats):
// rgb.txt and depth.txt ("timestamp path" per line, '#' comments), optional groundtruth.txt
// ("timestamp tx ty tz qx qy qz qw", world_T_camera in metres) and our own optional
// camera.json ({"fx", "fy", "cx", "cy", "width", "height"}).
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <tuple>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "io/image_codec.h"
#include "io/sequence_readers.h"
#include "io/text_lines.h"
#include "touchtrack/io/trajectory.h"
#include "touchtrack/core/error.h"

namespace touchtrack::sequence_detail {
namespace {

// TUM depth PNGs store 5000 units per metre.
constexpr float kTumDepthUnitM = 1.0F / 5000.0F;
// associate.py's default --max_difference: rgb and depth further apart are not a pair.
constexpr double kMaxAssociationGapS = 0.02;
constexpr const char* kDefaultIntrinsicsSource = "TUM ROS default (fx=fy=525, cx=319.5, cy=239.5)";

struct ListEntry {
  double timestamp_s = 0.0;
  std::string path;  // relative to the folder, as listed
  int line = 0;      // 1-based line in the list file
};

using text_detail::CheckIncreasing;
using text_detail::ForEachDataLine;
using text_detail::LineField;
using text_detail::ParseDouble;

std::vector<ListEntry> ReadImageList(const std::filesystem::path& file) {
  std::vector<ListEntry> entries;
  ForEachDataLine(file, [&](const std::vector<std::string>& tokens, int line) {
    ListEntry entry;
    if (tokens.size() != 2 || !ParseDouble(tokens[0], entry.timestamp_s)) {
      throw FieldError(file, LineField(line), "expected 'timestamp path' (seconds and an image file)");
    }
    CheckIncreasing(file, line, tokens[0], entry.timestamp_s,
                    entries.empty() ? std::nullopt : std::optional<double>(entries.back().timestamp_s));
    entry.path = tokens[1];
    entry.line = line;
    entries.push_back(std::move(entry));
  });
  return entries;
}

// associate.py: every (depth, rgb) pair closer than kMaxAssociationGapS, taken greedily from
// the closest, each frame used once. Result: per depth entry, the rgb index or -1.
std::vector<std::ptrdiff_t> Associate(const std::vector<ListEntry>& depth, const std::vector<ListEntry>& rgb) {
  std::vector<std::tuple<double, std::size_t, std::size_t>> candidates;  // (gap, depth index, rgb index)
  for (std::size_t d = 0; d < depth.size(); ++d) {
    const double t = depth[d].timestamp_s;
    auto it = std::lower_bound(rgb.begin(), rgb.end(), t - kMaxAssociationGapS,
                               [](const ListEntry& entry, double time) { return entry.timestamp_s < time; });
    for (; it != rgb.end() && it->timestamp_s < t + kMaxAssociationGapS; ++it) {
      const double gap = std::abs(it->timestamp_s - t);
      if (gap < kMaxAssociationGapS) candidates.emplace_back(gap, d, static_cast<std::size_t>(it - rgb.begin()));
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<std::ptrdiff_t> rgb_for_depth(depth.size(), -1);
  std::vector<bool> rgb_used(rgb.size(), false);
  for (const auto& [gap, d, r] : candidates) {
    if (rgb_for_depth[d] >= 0 || rgb_used[r]) continue;
    rgb_for_depth[d] = static_cast<std::ptrdiff_t>(r);
    rgb_used[r] = true;
  }
  return rgb_for_depth;
}

class TumSequenceReader final : public SequenceReader {
 public:
  explicit TumSequenceReader(const std::filesystem::path& folder) {
    info_.path = folder;
    info_.format = SequenceFormat::kTum;
    const std::filesystem::path depth_list = folder / "depth.txt";
    const std::filesystem::path rgb_list = folder / "rgb.txt";
    depth_ = ReadImageList(depth_list);
    if (depth_.empty()) throw FileError(depth_list, "lists no frames; expected 'timestamp path' lines");
    rgb_ = ReadImageList(rgb_list);
    rgb_for_depth_ = Associate(depth_, rgb_);

    for (std::size_t i = 0; i < depth_.size(); ++i) {
      CheckListed(folder / depth_[i].path, "depth.txt", depth_[i].line);
      if (rgb_for_depth_[i] >= 0) {
        const ListEntry& rgb = rgb_[static_cast<std::size_t>(rgb_for_depth_[i])];
        CheckListed(folder / rgb.path, "rgb.txt", rgb.line);
        ++info_.n_frames_with_color;
      }
    }
    info_.n_frames = depth_.size();
    info_.frame_ids.resize(depth_.size());
    for (std::size_t i = 0; i < depth_.size(); ++i) info_.frame_ids[i] = static_cast<std::int64_t>(i);
    info_.has_color = info_.n_frames_with_color > 0;
    info_.has_timestamps = true;
    info_.depth_unit_m = kTumDepthUnitM;

    const std::filesystem::path first_depth = folder / depth_.front().path;
    const PngHeader header = ReadPngHeader(first_depth);
    CheckDepthPngHeader(first_depth, header);
    info_.depth_width_px = header.width_px;
    info_.depth_height_px = header.height_px;
    ReadIntrinsics(folder / "camera.json");

    const std::filesystem::path ground_truth = folder / "groundtruth.txt";
    std::error_code error;
    if (std::filesystem::exists(ground_truth, error)) ground_truth_ = ReadTumTrajectory(ground_truth);
    info_.has_camera_ground_truth = !ground_truth_.empty();
  }

  [[nodiscard]] const SequenceInfo& info() const override { return info_; }

  [[nodiscard]] RgbdFrame ReadFrame(std::size_t position) override {
    const ListEntry& entry = depth_.at(position);
    RgbdFrame frame;
    const std::filesystem::path depth_file = info_.path / entry.path;
    frame.depth = ReadFrameImage(depth_file, [&] {
      return ReadDepthPng(depth_file, info_.depth_width_px, info_.depth_height_px, "like the first frame");
    });
    CheckDepthIsMeasured(depth_file, frame.depth, warned_no_depth_);
    frame.depth_unit_m = kTumDepthUnitM;
    frame.intrinsics = info_.intrinsics;
    frame.timestamp_s = entry.timestamp_s;
    frame.frame_index = static_cast<std::int64_t>(position);
    if (rgb_for_depth_.at(position) >= 0) {
      const std::filesystem::path color_file = info_.path / rgb_[static_cast<std::size_t>(rgb_for_depth_[position])].path;
      frame.color = ReadFrameImage(color_file, [&] { return ReadColorImage(color_file); });
      if (frame.color.width != frame.depth.width || frame.color.height != frame.depth.height) {
        throw FrameReadError(color_file, "colour image is " + std::to_string(frame.color.width) + "x" +
                                        std::to_string(frame.color.height) + "; expected " +
                                        std::to_string(frame.depth.width) + "x" +
                                        std::to_string(frame.depth.height) + " like its depth image (registered)");
      }
    }
    return frame;
  }

  [[nodiscard]] double TimestampS(std::size_t position) const override { return depth_.at(position).timestamp_s; }

  [[nodiscard]] std::vector<GroundTruthPose> ObjectGroundTruth(std::size_t /*position*/) const override {
    return {};
  }

  // world_T_camera at the depth frame's time: translation interpolated linearly, rotation
  // by slerp, between the two ground-truth samples around it; nullopt outside their range.
  [[nodiscard]] std::optional<Pose> CameraGroundTruth(std::size_t position) const override {
    const double t = depth_.at(position).timestamp_s;
    if (ground_truth_.empty() || t < ground_truth_.front().timestamp_s || t > ground_truth_.back().timestamp_s) {
      return std::nullopt;
    }
    const auto after = std::upper_bound(ground_truth_.begin(), ground_truth_.end(), t,
                                        [](double time, const TumPose& s) { return time < s.timestamp_s; });
    Eigen::Vector3d translation_m;
    Eigen::Quaterniond rotation;
    if (after == ground_truth_.end()) {  // t equals the last sample's time
      translation_m = ground_truth_.back().t_m;
      rotation = ground_truth_.back().q;
    } else {
      const TumPose& a = *(after - 1);
      const TumPose& b = *after;
      // Halved first: the difference of two finite times (±1e308) can overflow to inf, and inf/inf is NaN.
      const double alpha =
          std::clamp((0.5 * t - 0.5 * a.timestamp_s) / (0.5 * b.timestamp_s - 0.5 * a.timestamp_s), 0.0, 1.0);
      translation_m = (1.0 - alpha) * a.t_m + alpha * b.t_m;
      rotation = a.q.slerp(alpha, b.q);  // takes the shorter arc
    }
    Pose world_T_camera = Pose::Identity();
    world_T_camera.linear() = rotation.normalized().toRotationMatrix().cast<float>();
    world_T_camera.translation() = translation_m.cast<float>();
    return world_T_camera;
  }

 private:
  static void CheckListed(const std::filesystem::path& file, const char* list, int line) {
    std::error_code error;
    if (!std::filesystem::is_regular_file(file, error)) {
      throw FileError(file, std::string("missing; ") + list + " lists it on line " + std::to_string(line));
    }
  }

  void ReadIntrinsics(const std::filesystem::path& camera_file) {
    std::error_code error;
    if (std::filesystem::exists(camera_file, error)) {
      info_.intrinsics = ReadCameraJson(camera_file);
      if (info_.intrinsics.width_px != info_.depth_width_px || info_.intrinsics.height_px != info_.depth_height_px) {
        throw FileError(camera_file, "width x height " + std::to_string(info_.intrinsics.width_px) + "x" +
                                         std::to_string(info_.intrinsics.height_px) + " differ from the depth images' " +
                                         std::to_string(info_.depth_width_px) + "x" +
                                         std::to_string(info_.depth_height_px) + "; expected the depth image size");
      }
      info_.intrinsics_source = "camera.json";
      return;
    }
    info_.intrinsics = CameraIntrinsics::KinectV1();
    info_.intrinsics.width_px = info_.depth_width_px;
    info_.intrinsics.height_px = info_.depth_height_px;
    info_.intrinsics_source = kDefaultIntrinsicsSource;
  }

  SequenceInfo info_;
  bool warned_no_depth_ = false;
  std::vector<ListEntry> depth_;               // the frames, in depth.txt order
  std::vector<ListEntry> rgb_;
  std::vector<std::ptrdiff_t> rgb_for_depth_;  // per frame: index into rgb_, or -1
  std::vector<TumPose> ground_truth_;
};

}  // namespace

CameraIntrinsics ReadCameraJson(const std::filesystem::path& file) {
  const nlohmann::json root = ReadJsonFile(file);
  if (!root.is_object()) throw FileError(file, "expected a JSON object {fx, fy, cx, cy, width, height}");
  const auto number = [&](const char* key) {
    const auto it = root.find(key);
    if (it == root.end() || !it->is_number()) throw FieldError(file, key, "expected a number (pixels)");
    return it->get<double>();
  };
  const auto size = [&](const char* key) {
    const auto it = root.find(key);
    if (it == root.end() || !it->is_number_integer() || it->get<std::int64_t>() <= 0 ||
        it->get<std::int64_t>() > 1'000'000) {
      throw FieldError(file, key, "expected a positive integer (pixels)");
    }
    return static_cast<int>(it->get<std::int64_t>());
  };
  CameraIntrinsics intrinsics;
  intrinsics.fx_px = static_cast<float>(number("fx"));
  intrinsics.fy_px = static_cast<float>(number("fy"));
  intrinsics.cx_px = static_cast<float>(number("cx"));
  intrinsics.cy_px = static_cast<float>(number("cy"));
  intrinsics.width_px = size("width");
  intrinsics.height_px = size("height");
  if (const auto problem = intrinsics.Problem()) throw FileError(file, *problem);
  return intrinsics;
}

std::unique_ptr<SequenceReader> OpenTumFolder(const std::filesystem::path& folder) {
  return std::make_unique<TumSequenceReader>(folder);
}

}  // namespace touchtrack::sequence_detail
