// Streaming reader of a BOP scene folder. OpenBopScene reads and checks the JSON files and
// that every listed image exists; ReadFrame decodes one frame's images.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "io/bop_pose.h"
#include "io/image_codec.h"
#include "io/sequence_readers.h"
#include "touchtrack/core/error.h"

namespace touchtrack::sequence_detail {
namespace {

using nlohmann::json;

// A rotation read from cam_R_m2c must be this close to orthonormal (max |RᵀR − I|); the
// files store 10 significant digits, so real rotations are within 1e-8.
constexpr double kRotationTolerance = 1e-3;

struct BopFrameEntry {
  std::int64_t im_id = 0;
  CameraIntrinsics intrinsics;  // width/height from the first depth image
  float depth_unit_m = 0.001F;
  double timestamp_s = 0.0;
  bool color_is_jpg = false;    // rgb/NNNNNN.jpg rather than .png
};

std::string ImageName(std::int64_t im_id, const char* extension) {
  std::array<char, 32> name{};
  std::snprintf(name.data(), name.size(), "%06lld.%s", static_cast<long long>(im_id), extension);
  return name.data();
}

std::string ImIdField(std::int64_t im_id) { return "im_id " + std::to_string(im_id); }

std::int64_t ParseImId(const std::filesystem::path& file, const std::string& key) {
  std::int64_t im_id = -1;
  const char* end = key.data() + key.size();
  const auto [ptr, ec] = std::from_chars(key.data(), end, im_id);
  if (key.empty() || key.front() == '-' || ec != std::errc{} || ptr != end) {
    throw FileError(file, "key '" + key + "': expected a non-negative integer im_id");
  }
  return im_id;
}

const json& RootObject(const std::filesystem::path& file, const json& root) {
  if (!root.is_object()) throw FileError(file, "expected a JSON object keyed by im_id");
  return root;
}

// The n numbers of `object[key]`, or FieldError "<field>: expected an array of n numbers<unit>".
template <std::size_t N>
std::array<double, N> NumberArray(const std::filesystem::path& file, const std::string& parent_field,
                                  const json& object, const char* key, const char* unit) {
  const std::string field = parent_field + ": " + key;
  const std::string expected = "expected an array of " + std::to_string(N) + " numbers" + unit;
  const auto it = object.find(key);
  if (it == object.end() || !it->is_array() || it->size() != N) throw FieldError(file, field, expected);
  std::array<double, N> values{};
  for (std::size_t i = 0; i < N; ++i) {
    const json& element = (*it)[i];
    if (!element.is_number()) throw FieldError(file, field, expected);
    values[i] = element.get<double>();
  }
  return values;
}

std::string NumberText(double value) {
  std::ostringstream out;
  out.precision(9);
  out << value;
  return out.str();
}

struct SceneCamera {
  std::vector<BopFrameEntry> frames;  // sorted by im_id
};

SceneCamera ReadSceneCamera(const std::filesystem::path& file) {
  const json root = ReadJsonFile(file);
  RootObject(file, root);
  SceneCamera scene;
  scene.frames.reserve(root.size());
  for (const auto& [key, value] : root.items()) {
    BopFrameEntry entry;
    entry.im_id = ParseImId(file, key);
    const std::string field = ImIdField(entry.im_id);
    if (!value.is_object()) throw FieldError(file, field, "expected an object with cam_K and depth_scale");
    const auto k = NumberArray<9>(file, field, value, "cam_K", "");
    if (k[1] != 0.0 || k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0) {
      throw FieldError(file, field + ": cam_K",
                       "expected a pinhole matrix [fx, 0, cx, 0, fy, cy, 0, 0, 1] (row-major, no skew)");
    }
    entry.intrinsics.fx_px = static_cast<float>(k[0]);
    entry.intrinsics.cx_px = static_cast<float>(k[2]);
    entry.intrinsics.fy_px = static_cast<float>(k[4]);
    entry.intrinsics.cy_px = static_cast<float>(k[5]);
    const auto scale = value.find("depth_scale");
    if (scale == value.end() || !scale->is_number()) {
      throw FieldError(file, field + ": depth_scale", "expected a number (mm per depth unit)");
    }
    const double depth_scale_mm = scale->get<double>();
    if (!std::isfinite(depth_scale_mm) || depth_scale_mm <= 0.0) {
      throw FieldError(file, field + ": depth_scale",
                       NumberText(depth_scale_mm) + " is not a positive finite number; expected mm per depth unit > 0");
    }
    entry.depth_unit_m = static_cast<float>(depth_scale_mm * 0.001);
    scene.frames.push_back(entry);
  }
  if (scene.frames.empty()) throw FileError(file, "lists no frames; expected at least one im_id");
  std::sort(scene.frames.begin(), scene.frames.end(),
            [](const BopFrameEntry& a, const BopFrameEntry& b) { return a.im_id < b.im_id; });
  for (std::size_t i = 1; i < scene.frames.size(); ++i) {
    if (scene.frames[i].im_id == scene.frames[i - 1].im_id) {
      throw FieldError(file, ImIdField(scene.frames[i].im_id), "listed twice; expected each im_id once");
    }
  }
  return scene;
}

// BOP im_ids need not be contiguous (datasets often keep every n-th frame), but a step
// larger than the smallest one is a gap: frames missing from a recording. One warning line.
void WarnOfGaps(const std::filesystem::path& file, const std::vector<std::int64_t>& ids) {
  if (ids.size() < 3) return;
  std::int64_t step = ids[1] - ids[0];
  for (std::size_t i = 1; i < ids.size(); ++i) step = std::min(step, ids[i] - ids[i - 1]);
  std::size_t n_gaps = 0;
  std::int64_t n_missing = 0;
  std::size_t first = 0;
  for (std::size_t i = 1; i < ids.size(); ++i) {
    const std::int64_t gap = ids[i] - ids[i - 1];
    if (gap == step) continue;
    if (n_gaps++ == 0) first = i;
    n_missing += gap / step - 1;
  }
  if (n_gaps == 0) return;
  std::string line = "touchtrack: warning: ";
  line.append(file.string()).append(": the im_ids step by ").append(std::to_string(step));
  line.append(" but jump from ").append(std::to_string(ids[first - 1])).append(" to ").append(std::to_string(ids[first]));
  line.append(" (").append(std::to_string(n_missing)).append(" ids missing in ").append(std::to_string(n_gaps));
  line.append(n_gaps == 1 ? " place" : " places").append("); the frames are read as listed\n");
  std::fputs(line.c_str(), stderr);
}

class BopSceneReader final : public SequenceReader {
 public:
  // images_required false: the JSON files only (ground truth and timestamps; ReadFrame is not
  // for such a reader).
  BopSceneReader(const std::filesystem::path& folder, bool images_required) {
    info_.path = folder;
    info_.format = SequenceFormat::kBop;
    const std::filesystem::path camera_file = folder / "scene_camera.json";
    frames_ = ReadSceneCamera(camera_file).frames;
    info_.n_frames = frames_.size();
    info_.frame_ids.reserve(frames_.size());
    for (const BopFrameEntry& entry : frames_) info_.frame_ids.push_back(entry.im_id);
    WarnOfGaps(camera_file, info_.frame_ids);
    if (!images_required) {
      ReadGroundTruth(folder / "scene_gt.json");
      ReadTimestamps(folder / "frames.json");
      return;
    }

    // Every listed depth image exists; the first one's header gives the size. A scene of
    // ground truth only (`touchtrack simulate --truth-only`) has none: say that, not which one.
    RequireSomeDepthImage(camera_file);
    for (const BopFrameEntry& entry : frames_) {
      const std::filesystem::path depth = DepthPath(entry.im_id);
      std::error_code error;
      if (!std::filesystem::is_regular_file(depth, error)) {
        throw FileError(depth, "missing; scene_camera.json lists " + ImIdField(entry.im_id));
      }
    }
    const std::filesystem::path first_depth = DepthPath(frames_.front().im_id);
    const PngHeader header = ReadPngHeader(first_depth);
    CheckDepthPngHeader(first_depth, header);
    info_.depth_width_px = header.width_px;
    info_.depth_height_px = header.height_px;
    for (BopFrameEntry& entry : frames_) {
      entry.intrinsics.width_px = header.width_px;
      entry.intrinsics.height_px = header.height_px;
      if (const auto problem = entry.intrinsics.Problem()) {
        throw FieldError(camera_file, ImIdField(entry.im_id) + ": cam_K", *problem);
      }
    }
    info_.intrinsics = frames_.front().intrinsics;
    info_.depth_unit_m = frames_.front().depth_unit_m;
    info_.intrinsics_source = "scene_camera.json";

    FindColor();
    ReadGroundTruth(folder / "scene_gt.json");
    ReadTimestamps(folder / "frames.json");
    FindUnregisteredImages();
  }

  [[nodiscard]] const SequenceInfo& info() const override { return info_; }

  [[nodiscard]] RgbdFrame ReadFrame(std::size_t position) override {
    const BopFrameEntry& entry = frames_.at(position);
    RgbdFrame frame;
    const std::filesystem::path depth_file = DepthPath(entry.im_id);
    frame.depth = ReadFrameImage(depth_file, [&] {
      return ReadDepthPng(depth_file, info_.depth_width_px, info_.depth_height_px, "like the first frame");
    });
    CheckDepthIsMeasured(depth_file, frame.depth, warned_no_depth_);
    frame.depth_unit_m = entry.depth_unit_m;
    frame.intrinsics = entry.intrinsics;
    frame.timestamp_s = entry.timestamp_s;
    frame.frame_index = entry.im_id;
    if (info_.has_color) {
      const std::filesystem::path color_file = ColorPath(entry.im_id, entry.color_is_jpg);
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

  [[nodiscard]] double TimestampS(std::size_t position) const override { return frames_.at(position).timestamp_s; }

  [[nodiscard]] std::vector<GroundTruthPose> ObjectGroundTruth(std::size_t position) const override {
    if (ground_truth_.empty()) return {};
    return ground_truth_.at(position);
  }

  [[nodiscard]] std::optional<Pose> CameraGroundTruth(std::size_t /*position*/) const override {
    return std::nullopt;
  }

 private:
  [[nodiscard]] std::filesystem::path DepthPath(std::int64_t im_id) const {
    return info_.path / "depth" / ImageName(im_id, "png");
  }
  [[nodiscard]] std::filesystem::path ColorPath(std::int64_t im_id, bool jpg) const {
    return info_.path / "rgb" / ImageName(im_id, jpg ? "jpg" : "png");
  }

  // Throws unless depth/ holds at least one listed frame's image.
  void RequireSomeDepthImage(const std::filesystem::path& camera_file) const {
    std::error_code error;
    for (const BopFrameEntry& entry : frames_) {
      if (std::filesystem::is_regular_file(DepthPath(entry.im_id), error)) return;
    }
    throw FileError(info_.path / "depth",
                    "has none of the " + std::to_string(frames_.size()) + " depth images " + camera_file.filename().string() +
                        " lists (a scene of ground truth only, as `touchtrack simulate --truth-only` writes?); expected "
                        "depth/NNNNNN.png for every im_id");
  }

  // Position of im_id, or nullopt.
  [[nodiscard]] std::optional<std::size_t> PositionOf(std::int64_t im_id) const {
    const auto it = std::lower_bound(frames_.begin(), frames_.end(), im_id,
                                     [](const BopFrameEntry& entry, std::int64_t id) { return entry.im_id < id; });
    if (it == frames_.end() || it->im_id != im_id) return std::nullopt;
    return static_cast<std::size_t>(it - frames_.begin());
  }

  // Registered colour: rgb/ with at least one file means every frame must have its image.
  void FindColor() {
    const std::filesystem::path rgb = info_.path / "rgb";
    std::error_code error;
    if (!std::filesystem::is_directory(rgb, error) || std::filesystem::is_empty(rgb, error)) return;
    for (BopFrameEntry& entry : frames_) {
      if (std::filesystem::is_regular_file(ColorPath(entry.im_id, false), error)) continue;
      if (std::filesystem::is_regular_file(ColorPath(entry.im_id, true), error)) {
        entry.color_is_jpg = true;
        continue;
      }
      throw FileError(ColorPath(entry.im_id, false),
                      "missing (nor .jpg); scene_camera.json lists " + ImIdField(entry.im_id) +
                          " and rgb/ holds colour for other frames");
    }
    info_.has_color = true;
    info_.n_frames_with_color = frames_.size();
  }

  void ReadGroundTruth(const std::filesystem::path& file) {
    std::error_code error;
    if (!std::filesystem::exists(file, error)) return;
    const json root = ReadJsonFile(file);
    RootObject(file, root);
    ground_truth_.assign(frames_.size(), {});
    std::vector<int> obj_ids;
    for (const auto& [key, value] : root.items()) {
      const std::int64_t im_id = ParseImId(file, key);
      const std::string field = ImIdField(im_id);
      const std::optional<std::size_t> position = PositionOf(im_id);
      if (!position) throw FieldError(file, field, "not in scene_camera.json; expected ground truth of listed frames only");
      if (!value.is_array()) throw FieldError(file, field, "expected an array of {cam_R_m2c, cam_t_m2c, obj_id}");
      for (std::size_t i = 0; i < value.size(); ++i) {
        const json& instance = value[i];
        const std::string instance_field = field + ": instance " + std::to_string(i);
        if (!instance.is_object()) throw FieldError(file, instance_field, "expected an object {cam_R_m2c, cam_t_m2c, obj_id}");
        const auto r = NumberArray<9>(file, instance_field, instance, "cam_R_m2c", " (row-major rotation)");
        const auto t = NumberArray<3>(file, instance_field, instance, "cam_t_m2c", " (mm)");
        const auto obj = instance.find("obj_id");
        if (obj == instance.end() || !obj->is_number_integer() || obj->get<std::int64_t>() < 0 ||
            obj->get<std::int64_t>() > 1'000'000'000) {
          throw FieldError(file, instance_field + ": obj_id", "expected a non-negative integer");
        }
        const Eigen::Matrix3d rotation = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(r.data());
        const double orthonormal_error = (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
        if (!(orthonormal_error < kRotationTolerance) || !(rotation.determinant() > 0.0)) {
          throw FieldError(file, instance_field + ": cam_R_m2c", "expected a rotation matrix (orthonormal, determinant +1)");
        }
        if (!std::isfinite(t[0]) || !std::isfinite(t[1]) || !std::isfinite(t[2])) {
          throw FieldError(file, instance_field + ": cam_t_m2c", "expected finite numbers (mm)");
        }
        GroundTruthPose pose;
        pose.obj_id = static_cast<int>(obj->get<std::int64_t>());
        pose.camera_T_model = bop_pose::PoseOf(r, t);
        ground_truth_[*position].push_back(pose);
        obj_ids.push_back(pose.obj_id);
      }
    }
    std::sort(obj_ids.begin(), obj_ids.end());
    obj_ids.erase(std::unique(obj_ids.begin(), obj_ids.end()), obj_ids.end());
    info_.obj_ids = obj_ids;
    info_.has_object_ground_truth = !obj_ids.empty();
  }

  // frames.json, when present, gives timestamp_s for every frame; otherwise frames are
  // 1 / nominal_rate_hz apart from 0.
  void ReadTimestamps(const std::filesystem::path& file) {
    std::error_code error;
    if (!std::filesystem::exists(file, error)) {
      for (std::size_t i = 0; i < frames_.size(); ++i) {
        frames_[i].timestamp_s = static_cast<double>(i) / info_.nominal_rate_hz;
      }
      return;
    }
    const json root = ReadJsonFile(file);
    RootObject(file, root);
    std::vector<bool> seen(frames_.size(), false);
    for (const auto& [key, value] : root.items()) {
      const std::int64_t im_id = ParseImId(file, key);
      const std::string field = ImIdField(im_id);
      const std::optional<std::size_t> position = PositionOf(im_id);
      if (!position) throw FieldError(file, field, "not in scene_camera.json; expected timestamps of listed frames only");
      const auto stamp = value.is_object() ? value.find("timestamp_s") : value.end();
      if (!value.is_object() || stamp == value.end() || !stamp->is_number() || !std::isfinite(stamp->get<double>())) {
        throw FieldError(file, field + ": timestamp_s", "expected a finite number (seconds)");
      }
      frames_[*position].timestamp_s = stamp->get<double>();
      seen[*position] = true;
    }
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      if (!seen[i]) {
        throw FieldError(file, ImIdField(frames_[i].im_id),
                         "missing; expected timestamp_s for every im_id in scene_camera.json");
      }
    }
    info_.has_timestamps = true;
  }

  void FindUnregisteredImages() {
    constexpr std::string_view kPrefix = "scene_camera_";
    constexpr std::string_view kSuffix = ".json";
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator(info_.path, error)) {
      const std::string name = entry.path().filename().string();
      if (name.size() <= kPrefix.size() + kSuffix.size() || name.rfind(kPrefix, 0) != 0 ||
          name.compare(name.size() - kSuffix.size(), kSuffix.size(), kSuffix) != 0) {
        continue;
      }
      const std::string type = name.substr(kPrefix.size(), name.size() - kPrefix.size() - kSuffix.size());
      if (std::filesystem::is_directory(info_.path / type, error)) info_.unregistered_image_types.push_back(type);
    }
    std::sort(info_.unregistered_image_types.begin(), info_.unregistered_image_types.end());
  }

  SequenceInfo info_;
  bool warned_no_depth_ = false;
  std::vector<BopFrameEntry> frames_;                       // sorted by im_id; position = index
  std::vector<std::vector<GroundTruthPose>> ground_truth_;  // per position, or empty without scene_gt.json
};

}  // namespace

std::unique_ptr<SequenceReader> OpenBopScene(const std::filesystem::path& scene_folder) {
  return std::make_unique<BopSceneReader>(scene_folder, true);
}

SequenceGroundTruth ReadBopSceneGroundTruth(const std::filesystem::path& scene_folder) {
  const BopSceneReader reader(scene_folder, false);
  SequenceGroundTruth truth;
  for (std::size_t i = 0; i < reader.size(); ++i) {
    truth.timestamps_s.push_back(reader.TimestampS(i));
    truth.objects.push_back(reader.ObjectGroundTruth(i));
  }
  return truth;
}

}  // namespace touchtrack::sequence_detail
