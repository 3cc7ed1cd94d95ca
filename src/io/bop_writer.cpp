// BopSceneWriter: images are written as frames come (one PNG each, atomically), the JSON
// files only by Finish(), from what Write() kept in memory (a few dozen bytes per frame), so
// a 30 Hz recorder pays no per-frame cost that grows with the sequence.
#include <array>
#include <charconv>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/bop_pose.h"
#include "io/image_codec.h"
#include "touchtrack/core/error.h"
#include "touchtrack/io/sequence.h"

namespace touchtrack {
namespace {

using OrderedJson = nlohmann::ordered_json;

// Depth units closer than this (relative) are the same unit: no rescaling.
constexpr double kSameUnitTolerance = 1e-6;

using json_numbers::FloatForJson;         // 476.053619F is written as 476.053619, not 476.05361938476562
using json_numbers::MillimetresForJson;  // 0.0001F m is written as 0.1 (not 0.099999994) and reads back as 0.0001F

std::string ImageName(std::int64_t im_id) {
  std::array<char, 32> name{};
  std::snprintf(name.data(), name.size(), "%06lld.png", static_cast<long long>(im_id));
  return name.data();
}

// Depth in the frame's unit → depth in the writer's unit, rounded to the nearest unit. A
// value too large for uint16 becomes 0 (no measurement) rather than a wrong, clipped depth.
DepthImage RescaleDepth(const DepthImage& depth, double factor) {
  DepthImage rescaled(depth.width, depth.height);
  for (std::size_t i = 0; i < depth.pixels.size(); ++i) {
    const double value = std::round(static_cast<double>(depth.pixels[i]) * factor);
    rescaled.pixels[i] = value > 65535.0 ? std::uint16_t{0} : static_cast<std::uint16_t>(value);
  }
  return rescaled;
}

void CreateFolder(const std::filesystem::path& folder) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) throw FileError(folder, "cannot create the folder (" + error.message() + ")");
}

// {"<im_id>": value, ...} with one im_id per line, in increasing im_id order (as BOP's files).
std::string JsonByImId(const std::map<std::int64_t, OrderedJson>& entries) {
  std::string text = "{\n";
  std::size_t i = 0;
  for (const auto& [im_id, value] : entries) {
    text += "  \"" + std::to_string(im_id) + "\": " + value.dump();
    text += ++i < entries.size() ? ",\n" : "\n";
  }
  text += "}\n";
  return text;
}

// The images of one frame, to encode and write.
struct ImageJob {
  std::int64_t im_id = 0;
  std::filesystem::path depth_file;
  std::filesystem::path color_file;  // empty: no colour
  DepthImage depth;
  ColorImage color;

  void Run() const {
    WriteDepthPng(depth_file, depth);
    if (!color_file.empty()) WriteColorPng(color_file, color);
  }
};

// Background threads that run ImageJobs; job buffers are recycled so that copying a frame
// in does not page-fault fresh memory every frame. The first error is kept and rethrown.
class EncoderPool {
 public:
  EncoderPool(int n_threads, int max_pending) : max_pending_(static_cast<std::size_t>(std::max(1, max_pending))) {
    for (int i = 0; i < n_threads; ++i) threads_.emplace_back([this] { Work(); });
  }
  ~EncoderPool() {
    {
      const std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    changed_.notify_all();
    for (std::thread& thread : threads_) thread.join();
  }
  EncoderPool(const EncoderPool&) = delete;
  EncoderPool& operator=(const EncoderPool&) = delete;

  // A job to fill (recycled when one is free), waiting while max_pending are queued or running.
  std::unique_ptr<ImageJob> Acquire() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [this] { return queue_.size() + n_running_ < max_pending_; });
    RethrowLocked();
    if (free_.empty()) return std::make_unique<ImageJob>();
    std::unique_ptr<ImageJob> job = std::move(free_.back());
    free_.pop_back();
    return job;
  }
  void Submit(std::unique_ptr<ImageJob> job) {
    {
      const std::lock_guard lock(mutex_);
      queue_.push_back(std::move(job));
    }
    changed_.notify_all();
  }
  // Waits until every submitted job ran; rethrows the first error.
  void Drain() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [this] { return queue_.empty() && n_running_ == 0; });
    RethrowLocked();
  }

  // The im_ids whose images failed since the last call (their files are missing or partial).
  std::vector<std::int64_t> TakeFailed() {
    const std::lock_guard lock(mutex_);
    std::vector<std::int64_t> failed;
    failed.swap(failed_);
    return failed;
  }

 private:
  void Work() {
    std::unique_lock lock(mutex_);
    for (;;) {
      changed_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping, nothing left
      std::unique_ptr<ImageJob> job = std::move(queue_.front());
      queue_.pop_front();
      ++n_running_;
      lock.unlock();
      std::exception_ptr failure;
      try {
        job->Run();
      } catch (...) {
        failure = std::current_exception();
      }
      lock.lock();
      if (failure && !error_) error_ = failure;
      if (failure) failed_.push_back(job->im_id);
      --n_running_;
      free_.push_back(std::move(job));
      changed_.notify_all();
    }
  }
  void RethrowLocked() {
    if (!error_) return;
    std::exception_ptr error = error_;
    error_ = nullptr;
    std::rethrow_exception(error);
  }

  const std::size_t max_pending_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::unique_ptr<ImageJob>> queue_;
  std::vector<std::unique_ptr<ImageJob>> free_;
  std::size_t n_running_ = 0;
  bool stopping_ = false;
  std::exception_ptr error_;
  std::vector<std::int64_t> failed_;
  std::vector<std::thread> threads_;
};

}  // namespace

struct BopSceneWriter::State {
  struct FrameRecord {
    CameraIntrinsics intrinsics;
    double timestamp_s = 0.0;
    std::vector<GroundTruthPose> ground_truth;
  };
  std::filesystem::path folder;
  BopWriterOptions options;
  std::map<std::int64_t, FrameRecord> frames;  // by im_id
  bool any_ground_truth = false;
  bool finished = false;                       // Finish() ran since the last Write()
  std::optional<bool> frames_have_color;       // decided by the first frame
  std::unique_ptr<EncoderPool> encoders;       // null: Write() writes the images itself
};

BopSceneWriter::BopSceneWriter(std::filesystem::path folder, BopWriterOptions options)
    : state_(std::make_unique<State>()) {
  state_->folder = std::move(folder);
  state_->options = options;
  if (!std::isfinite(options.depth_unit_m) || options.depth_unit_m <= 0.0F) {
    throw FieldError(state_->folder, "depth_unit_m",
                     std::to_string(options.depth_unit_m) + " is not a positive finite number; expected metres per unit > 0");
  }
  if (options.n_encoder_threads < 0 || options.n_encoder_threads > 64) {
    throw FieldError(state_->folder, "n_encoder_threads",
                     std::to_string(options.n_encoder_threads) + " is out of range; expected 0 to 64");
  }
  if (!options.write_images) {
    CreateFolder(state_->folder);
    return;
  }
  CreateFolder(state_->folder / "depth");
  if (options.write_color) CreateFolder(state_->folder / "rgb");
  if (options.n_encoder_threads > 0) {
    state_->encoders = std::make_unique<EncoderPool>(options.n_encoder_threads, options.max_pending_frames);
  }
}

BopSceneWriter::~BopSceneWriter() {
  if (!state_ || state_->finished) return;
  try {
    Finish();
  } catch (const std::exception& error) {
    // A destructor cannot throw; this is the one place a writer error can only be printed.
    std::cerr << "touchtrack: " << error.what() << '\n';
  } catch (...) {
    std::cerr << "touchtrack: " << state_->folder.string() << ": cannot finish the BOP scene\n";
  }
}

void BopSceneWriter::Write(const RgbdFrame& frame, const std::vector<GroundTruthPose>& ground_truth) {
  State& s = *state_;
  const std::string field = "frame_index " + std::to_string(frame.frame_index);
  if (frame.frame_index < 0) throw FieldError(s.folder, field, "expected a non-negative frame_index (it is the BOP im_id)");
  if (s.frames.count(frame.frame_index) != 0) {
    throw FieldError(s.folder, field, "written twice; expected each frame_index (BOP im_id) once");
  }
  if (const auto problem = frame.intrinsics.Problem()) throw FieldError(s.folder, field + ": intrinsics", *problem);
  if (!s.options.write_images) {
    s.frames.emplace(frame.frame_index, State::FrameRecord{frame.intrinsics, frame.timestamp_s, ground_truth});
    s.any_ground_truth = s.any_ground_truth || !ground_truth.empty();
    s.finished = false;
    return;
  }
  if (frame.depth.empty()) throw FieldError(s.folder, field, "empty depth image; expected a depth image");
  if (frame.intrinsics.width_px != frame.depth.width || frame.intrinsics.height_px != frame.depth.height) {
    throw FieldError(s.folder, field + ": intrinsics",
                     "are for a " + std::to_string(frame.intrinsics.width_px) + "x" +
                         std::to_string(frame.intrinsics.height_px) + " image; expected the depth size " +
                         std::to_string(frame.depth.width) + "x" + std::to_string(frame.depth.height));
  }
  if (!std::isfinite(frame.depth_unit_m) || frame.depth_unit_m <= 0.0F) {
    throw FieldError(s.folder, field + ": depth_unit_m", "expected a positive finite number (metres per unit)");
  }
  const bool with_color = s.options.write_color && frame.HasColor();
  if (with_color && (frame.color.width != frame.depth.width || frame.color.height != frame.depth.height)) {
    throw FieldError(s.folder, field, "colour is " + std::to_string(frame.color.width) + "x" +
                                          std::to_string(frame.color.height) + "; expected the depth size " +
                                          std::to_string(frame.depth.width) + "x" + std::to_string(frame.depth.height));
  }
  if (s.frames_have_color && *s.frames_have_color != with_color) {
    throw FieldError(s.folder, field,
                     with_color ? "has colour but earlier frames had none; expected colour on every frame or on none"
                                : "has no colour but earlier frames had; expected colour on every frame or on none");
  }

  const double factor = static_cast<double>(frame.depth_unit_m) / static_cast<double>(s.options.depth_unit_m);
  const bool same_unit = std::abs(factor - 1.0) <= kSameUnitTolerance;
  const std::filesystem::path depth_file = s.folder / "depth" / ImageName(frame.frame_index);
  const std::filesystem::path color_file = with_color ? s.folder / "rgb" / ImageName(frame.frame_index) : "";
  if (s.encoders) {
    std::unique_ptr<ImageJob> job;
    try {
      job = s.encoders->Acquire();  // rethrows an earlier image's error
    } catch (...) {
      for (const std::int64_t im_id : s.encoders->TakeFailed()) s.frames.erase(im_id);
      throw;
    }
    job->im_id = frame.frame_index;
    job->depth_file = depth_file;
    job->color_file = color_file;
    if (same_unit) {
      job->depth.width = frame.depth.width;
      job->depth.height = frame.depth.height;
      job->depth.pixels.assign(frame.depth.pixels.begin(), frame.depth.pixels.end());
    } else {
      job->depth = RescaleDepth(frame.depth, factor);
    }
    if (with_color) {
      job->color.width = frame.color.width;
      job->color.height = frame.color.height;
      job->color.pixels.assign(frame.color.pixels.begin(), frame.color.pixels.end());
    }
    s.encoders->Submit(std::move(job));
  } else {
    if (same_unit) {
      WriteDepthPng(depth_file, frame.depth);
    } else {
      WriteDepthPng(depth_file, RescaleDepth(frame.depth, factor));
    }
    if (with_color) WriteColorPng(color_file, frame.color);
  }

  s.frames_have_color = with_color;
  s.frames.emplace(frame.frame_index, State::FrameRecord{frame.intrinsics, frame.timestamp_s, ground_truth});
  s.any_ground_truth = s.any_ground_truth || !ground_truth.empty();
  s.finished = false;
}

void BopSceneWriter::Finish() {
  State& s = *state_;
  if (s.encoders) {
    // The JSON lists only frames whose images exist: a frame whose image could not be
    // written (a full disk) is dropped from it, here and on every later Finish().
    const auto forget_failed = [&s] {
      for (const std::int64_t im_id : s.encoders->TakeFailed()) s.frames.erase(im_id);
    };
    try {
      s.encoders->Drain();
    } catch (...) {
      forget_failed();
      throw;
    }
    forget_failed();
  }
  const double depth_scale_mm = MillimetresForJson(s.options.depth_unit_m);
  std::map<std::int64_t, OrderedJson> cameras;
  std::map<std::int64_t, OrderedJson> timestamps;
  std::map<std::int64_t, OrderedJson> poses;
  for (const auto& [im_id, record] : s.frames) {
    const CameraIntrinsics& k = record.intrinsics;
    OrderedJson camera;
    camera["cam_K"] = {FloatForJson(k.fx_px), 0.0, FloatForJson(k.cx_px), 0.0, FloatForJson(k.fy_px),
                       FloatForJson(k.cy_px), 0.0, 0.0, 1.0};
    camera["depth_scale"] = depth_scale_mm;
    cameras.emplace(im_id, std::move(camera));
    OrderedJson stamp;
    stamp["timestamp_s"] = record.timestamp_s;  // nlohmann writes doubles round-trip exact
    timestamps.emplace(im_id, std::move(stamp));
    if (!s.any_ground_truth) continue;
    OrderedJson instances = OrderedJson::array();
    for (const GroundTruthPose& pose : record.ground_truth) {
      OrderedJson instance;
      const bop_pose::BopPoseNumbers numbers = bop_pose::NumbersOf(pose.camera_T_model);
      instance["cam_R_m2c"] = numbers.cam_R_m2c;
      instance["cam_t_m2c"] = numbers.cam_t_m2c_mm;
      instance["obj_id"] = pose.obj_id;
      instances.push_back(std::move(instance));
    }
    poses.emplace(im_id, std::move(instances));
  }
  // scene_camera.json last: it is what makes the folder a BOP scene for OpenSequence.
  if (s.any_ground_truth) WriteFileAtomically(s.folder / "scene_gt.json", JsonByImId(poses), FileSync::kToDisk);
  WriteFileAtomically(s.folder / "frames.json", JsonByImId(timestamps), FileSync::kToDisk);
  WriteFileAtomically(s.folder / "scene_camera.json", JsonByImId(cameras), FileSync::kToDisk);
  s.finished = true;
}

std::size_t BopSceneWriter::n_written() const { return state_->frames.size(); }

Pose BopStoredPose(const Pose& camera_T_model) {
  const bop_pose::BopPoseNumbers numbers = bop_pose::NumbersOf(camera_T_model);
  return bop_pose::PoseOf(numbers.cam_R_m2c, numbers.cam_t_m2c_mm);
}

}  // namespace touchtrack
