// Recorded RGB-D sequences: a streaming reader (one frame in memory at a time) for BOP
// scenes and TUM RGB-D folders, and a writer of BOP scenes, our native format.
//
// BOP scene folder: scene_camera.json (per im_id: cam_K, depth_scale in mm per unit),
// scene_gt.json (per im_id: a list of {cam_R_m2c row-major, cam_t_m2c mm, obj_id}),
// depth/NNNNNN.png (uint16), rgb/NNNNNN.png or .jpg (registered colour), and our
// frames.json (per im_id: timestamp_s). A BOP dataset root with one scene under test/,
// val/ or train/ is accepted too.
// TUM folder: rgb.txt, depth.txt (timestamp path per line; depth scale 5000 per metre),
// optional groundtruth.txt (timestamp tx ty tz qx qy qz qw: world_T_camera, metres).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "touchtrack/core/camera_intrinsics.h"
#include "touchtrack/core/error.h"
#include "touchtrack/core/pose.h"
#include "touchtrack/core/rgbd_frame.h"

namespace touchtrack {

// kSimulated: a scenario's scene simulated as it is read (sim/simulated_sequence.h), no files.
enum class SequenceFormat { kBop, kTum, kSimulated };
[[nodiscard]] std::string_view SequenceFormatName(SequenceFormat format);  // "BOP", "TUM", "simulated"

// One object instance's true pose in a frame.
struct GroundTruthPose {
  int obj_id = 0;
  Pose camera_T_model = Pose::Identity();  // metres
};

struct SequenceInfo {
  std::filesystem::path path;               // the scene folder actually read
  SequenceFormat format = SequenceFormat::kBop;
  std::size_t n_frames = 0;
  std::vector<std::int64_t> frame_ids;      // BOP im_ids in order, or TUM positions 0..n-1
  CameraIntrinsics intrinsics;              // of the first frame (BOP may vary them per frame)
  int depth_width_px = 0;                   // read from the first depth image's header
  int depth_height_px = 0;
  float depth_unit_m = 0.001F;              // of the first frame
  bool has_color = false;                   // registered colour present
  bool has_object_ground_truth = false;     // BOP scene_gt.json
  bool has_camera_ground_truth = false;     // TUM groundtruth.txt
  std::vector<int> obj_ids;                 // objects named in the ground truth
  bool has_timestamps = false;              // frames.json or TUM; otherwise frame position / nominal_rate_hz
  double nominal_rate_hz = 30.0;
  // Where the intrinsics came from: "scene_camera.json" (BOP, cam_K per frame), "camera.json"
  // (TUM, our own optional file) or "TUM ROS default (fx=fy=525, cx=319.5, cy=239.5)".
  std::string intrinsics_source;
  // Frames that get colour: n_frames (BOP with rgb/), 0 (no colour), or the TUM depth frames
  // that have an rgb frame within 0.02 s.
  std::size_t n_frames_with_color = 0;
  // BOP image folders beside depth/ that are NOT registered to it, each with its own
  // scene_camera_<type>.json (e.g. "rgb_unregistered", "gray_unregistered"). They are only
  // reported here; RgbdFrame::color is never read from them.
  std::vector<std::string> unregistered_image_types;
};

// A frame whose image could not be read (corrupt, truncated, of another size than the first
// frame, 8-bit, or all at the maximum 65535): streaming skips it with one warning line on
// stderr and keeps it as data (SequenceReader::skipped_frames, FramePrefetcher::TakeSkipped).
struct SkippedFrame {
  std::size_t position = 0;    // in the reader
  std::int64_t frame_id = 0;   // BOP im_id or TUM position (the `frame` of track's JSON lines)
  double timestamp_s = 0.0;
  std::string file;            // the image that could not be read
  std::string reason;          // what was wrong with it
};

// What ReadFrame throws for one frame's unusable image (the sequence itself is fine, the
// other frames may read): what() is "<file>: <reason>".
class FrameReadError : public Error {
 public:
  FrameReadError(const std::filesystem::path& file, const std::string& reason);
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  std::string reason_;
};

class SequenceReader;
// The skip of frame `position` of `reader` that ReadFrame rejected with `error`.
[[nodiscard]] SkippedFrame MakeSkippedFrame(const SequenceReader& reader, std::size_t position, const FrameReadError& error);
// The skip as a JSON line for track's output (no newline):
// {"type":"frame_skipped","frame":N,"timestamp_s":T,"file":"…","reason":"…"}.
[[nodiscard]] std::string SkippedFrameJsonLine(const SkippedFrame& skipped);
// Prints "touchtrack: warning: <file>: <reason>; skipped frame <id>" on stderr.
void WarnSkippedFrame(const SkippedFrame& skipped);
// The Error for a sequence none of whose frames could be read.
[[nodiscard]] Error NoReadableFrameError(const std::filesystem::path& sequence, const std::vector<SkippedFrame>& skipped);

class SequenceReader {
 public:
  virtual ~SequenceReader() = default;
  [[nodiscard]] virtual const SequenceInfo& info() const = 0;
  [[nodiscard]] std::size_t size() const { return info().n_frames; }

  // Decodes the frame at `position` (0 ≤ position < size()). Throws FrameReadError naming
  // the image file for an unreadable, 8-bit, wrongly sized or all-65535 depth image (or an
  // unreadable colour image). A depth image without any measurement (all 0) is returned,
  // with one warning line on stderr for the first such frame.
  [[nodiscard]] virtual RgbdFrame ReadFrame(std::size_t position) = 0;
  // That frame's time in seconds, without decoding it (frames.json, TUM lists, or the
  // position over nominal_rate_hz).
  [[nodiscard]] virtual double TimestampS(std::size_t position) const = 0;
  // Object ground truth of that frame (empty when there is none).
  [[nodiscard]] virtual std::vector<GroundTruthPose> ObjectGroundTruth(std::size_t position) const = 0;
  // world_T_camera at that frame's time (TUM, interpolated), or nullopt.
  [[nodiscard]] virtual std::optional<Pose> CameraGroundTruth(std::size_t position) const = 0;

  // Streaming: the next readable frame, or nullopt at the end. A frame ReadFrame rejects
  // with FrameReadError is skipped with a warning (WarnSkippedFrame) and kept in
  // skipped_frames(); when the end is reached without one readable frame, throws
  // NoReadableFrameError.
  [[nodiscard]] std::optional<RgbdFrame> Next();
  [[nodiscard]] const std::vector<SkippedFrame>& skipped_frames() const { return skipped_; }

 private:
  std::size_t next_position_ = 0;
  std::size_t n_returned_ = 0;
  std::vector<SkippedFrame> skipped_;
};

// Detects the format from the folder's contents and opens it; everything listed is
// checked to exist (a listed frame without its depth image is an error naming the file; a
// BOP scene without any depth image, as `simulate --truth-only` writes, one naming depth/).
// Throws Error naming the folder and what was expected when it is neither format.
[[nodiscard]] std::unique_ptr<SequenceReader> OpenSequence(const std::filesystem::path& folder);

// A BOP scene's ground truth, its images neither read nor required (so also a scene of
// `simulate --truth-only`): each listed frame's timestamp and object poses, in im_id order.
// `folder` is a scene or a dataset of one scene, as for OpenSequence; bad JSON files throw
// as there.
struct SequenceGroundTruth {
  std::vector<double> timestamps_s;
  std::vector<std::vector<GroundTruthPose>> objects;  // per frame
};
[[nodiscard]] SequenceGroundTruth ReadBopGroundTruth(const std::filesystem::path& folder);

struct BopWriterOptions {
  float depth_unit_m = 0.001F;  // stored as depth_scale = depth_unit_m × 1000 (mm per unit)
  bool write_color = true;      // rgb/NNNNNN.png when the frame has colour
  // false: no images at all, only the JSON files (cameras, timestamps, ground truth): a scene
  // to score against, fast, that no reader can play. Write() then takes frames without
  // depth (their intrinsics, timestamp_s and frame_index are what is kept).
  bool write_images = true;
  // 0: Write() encodes and writes the images itself. N > 0: N background threads do, and
  // Write() only copies the frame (into recycled buffers), waiting while
  // max_pending_frames are not yet written. PNG encoding (~20–40 ms a noisy frame) then
  // overlaps whatever produces the frames.
  int n_encoder_threads = 0;
  int max_pending_frames = 8;
};

// Writes a BOP scene folder frame by frame. Images are written as they come; the JSON
// files are rewritten atomically (temporary file + rename) by Finish(), so a reader never
// sees a half-written file. Frames must share one depth unit (their depth is rescaled to
// the writer's otherwise).
class BopSceneWriter {
 public:
  BopSceneWriter(std::filesystem::path folder, BopWriterOptions options = {});
  ~BopSceneWriter();  // calls Finish() if it was not called; never throws
  BopSceneWriter(const BopSceneWriter&) = delete;
  BopSceneWriter& operator=(const BopSceneWriter&) = delete;

  // Writes depth (and colour) of `frame` under its frame_index as im_id (or, with encoder
  // threads, queues them; an error of a queued image is thrown by a later Write or Finish).
  // Depth in another unit is rescaled to the writer's, rounded to the nearest unit; a value
  // beyond uint16 becomes 0 (no measurement). Colour must be on every frame or on none.
  // Throws Error for a duplicate or negative frame_index or unusable intrinsics.
  void Write(const RgbdFrame& frame, const std::vector<GroundTruthPose>& ground_truth = {});
  // Waits for queued images, then writes scene_camera.json, frames.json and, if any frame
  // had ground truth, scene_gt.json.
  // May be called again after further Write()s (a checkpoint); each call rewrites all three.
  // A frame whose image could not be written (a full disk: the error is thrown once) is left
  // out of them, by this and every later call, so every listed frame reads back.
  void Finish();
  [[nodiscard]] std::size_t n_written() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// camera_T_model as a BOP scene stores it (scene_gt.json: floats at their shortest decimal,
// millimetres) and OpenSequence reads it back (the nearest rotation): a sequence that is not
// read from files gives this to give the same ground truth as its written scene.
[[nodiscard]] Pose BopStoredPose(const Pose& camera_T_model);

}  // namespace touchtrack
