// touch_gt.json: a header (format, version, scene facts, zones, trials), then one frame per
// line so the file stays readable and diffable however long the scene is. The zones' JSON
// is the zone file's (io/zone_file.h).
#include "touchtrack/io/touch_truth.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/image_codec.h"
#include "io/sequence_readers.h"
#include "io/json_fields.h"
#include "io/json_numbers.h"
#include "touchtrack/core/error.h"
#include "touchtrack/io/zone_file.h"

namespace touchtrack {
namespace {

using OrderedJson = nlohmann::ordered_json;
using nlohmann::json;
namespace fs = std::filesystem;

using json_numbers::FloatForJson;
using json_numbers::MillimetreArray;
using json_numbers::MillimetresForJson;

OrderedJson TrialJson(const TouchTrial& trial) {
  OrderedJson out;
  out["trial"] = trial.trial_index;
  out["zone"] = trial.zone_id;
  out["contact_model_mm"] = MillimetreArray(trial.contact_model_m);
  out["hovers"] = trial.hovers;
  out["start_im_id"] = trial.start_im_id;
  out["touch_start_im_id"] = trial.touch_start_im_id;
  out["touch_end_im_id"] = trial.touch_end_im_id;
  out["end_im_id"] = trial.end_im_id;
  return out;
}

OrderedJson FrameJson(const TouchTruthFrame& frame) {
  OrderedJson out;
  out["im_id"] = frame.im_id;
  out["timestamp_s"] = frame.timestamp_s;
  out["touching"] = frame.touching;
  out["hovering"] = frame.hovering;
  out["instructed_zone"] = frame.instructed_zone_id;
  out["touched_zone"] = frame.touched_zone_id;
  out["trial"] = frame.trial_index;
  out["contact_model_mm"] = frame.contact_model_m ? MillimetreArray(*frame.contact_model_m) : OrderedJson(nullptr);
  out["fingertip_centre_model_mm"] = MillimetreArray(frame.fingertip_centre_model_m);
  out["fingertip_tip_model_mm"] = MillimetreArray(frame.fingertip_tip_model_m);
  out["fingertip_centre_camera_mm"] = MillimetreArray(frame.fingertip_centre_camera_m);
  out["fingertip_tip_camera_mm"] = MillimetreArray(frame.fingertip_tip_camera_m);
  out["fingertip_distance_mm"] = MillimetresForJson(frame.fingertip_distance_m);
  return out;
}

constexpr double kMetresPerMm = 0.001;
constexpr std::int64_t kMaxImId = std::numeric_limits<std::int64_t>::max();
constexpr int kMaxInt = std::numeric_limits<int>::max();

void CheckZoneId(const fs::path& file, const ZoneSet& zones, const JsonFields& f, const char* key, int id) {
  if (id != kNoZone && zones.Find(id) == nullptr) {
    throw FieldError(file, f.Name(key), std::to_string(id) + " is not a zone of this file; expected -1 or a zone id");
  }
}

}  // namespace

void WriteTouchTruth(const fs::path& file, const TouchTruth& truth) {
  OrderedJson header;
  header["format"] = kTouchTruthFormat;
  header["version"] = kTouchTruthVersion;
  header["length_unit"] = "mm";
  header["participant"] = truth.participant;
  header["n_zones"] = truth.n_zones;
  header["description"] = truth.description;
  header["finger_radius_mm"] = MillimetresForJson(truth.finger_radius_m);
  header["hover_height_mm"] = MillimetresForJson(truth.hover_height_m);
  // The header's keys, one per line; zones and trials one per line; frames one per line.
  std::string text = "{\n";
  for (const auto& [key, value] : header.items()) text += "  \"" + key + "\": " + value.dump() + ",\n";
  const auto add_list = [&text](const char* key, const auto& items, const auto& to_text, bool last) {
    text += "  \"";
    text += key;
    text += "\": [";
    for (std::size_t i = 0; i < items.size(); ++i) {
      text += i == 0 ? "\n    " : ",\n    ";
      text += to_text(items[i]);
    }
    text += items.empty() ? "]" : "\n  ]";
    text += last ? "\n" : ",\n";
  };
  add_list("zones", truth.zones.zones(), ZoneJsonText, false);
  add_list("trials", truth.trials, [](const TouchTrial& trial) { return TrialJson(trial).dump(); }, false);
  add_list("frames", truth.frames, [](const TouchTruthFrame& frame) { return FrameJson(frame).dump(); }, true);
  text += "}\n";
  WriteFileAtomically(file, text, FileSync::kToDisk);
}

TouchTruth ReadTouchTruth(const fs::path& file) {
  const json root = sequence_detail::ReadJsonFile(file);
  if (!root.is_object()) throw FileError(file, std::string("expected a JSON object (") + kTouchTruthFormat + ")");
  const JsonFields top(file, root, "");
  const std::string format = top.String("format");
  if (format != kTouchTruthFormat) {
    throw FieldError(file, "format", "'" + format + "' is not touch ground truth; expected '" + kTouchTruthFormat + "'");
  }
  const int version = top.Int("version", 1, kMaxInt);
  if (version > kTouchTruthVersion) {
    throw FieldError(file, "version", std::to_string(version) + " is newer than this reader; expected at most " +
                                          std::to_string(kTouchTruthVersion));
  }
  const std::string unit = top.String("length_unit");
  if (unit != "mm") throw FieldError(file, "length_unit", "'" + unit + "'; expected mm");

  TouchTruth truth;
  truth.participant = top.Int("participant", 0, kMaxInt);
  truth.n_zones = top.Int("n_zones", 0, kMaxInt);
  truth.description = top.String("description");
  truth.finger_radius_m = top.Mm("finger_radius_mm");
  truth.hover_height_m = top.Mm("hover_height_mm");

  truth.zones = ParseShapeZones(file, top.Array("zones").dump(), "zones");

  const json& trials_json = top.Array("trials");
  for (std::size_t i = 0; i < trials_json.size(); ++i) {
    const std::string field = "trials[" + std::to_string(i) + "]";
    if (!trials_json[i].is_object()) throw FieldError(file, field, "expected an object");
    const JsonFields f(file, trials_json[i], field);
    TouchTrial trial;
    trial.trial_index = f.Int("trial", 0, kMaxInt);
    trial.zone_id = f.Int("zone", kNoZone, kMaxInt);
    CheckZoneId(file, truth.zones, f, "zone", trial.zone_id);
    trial.contact_model_m = f.Vector("contact_model_mm", kMetresPerMm, " (mm)");
    trial.hovers = f.Bool("hovers");
    trial.start_im_id = f.Integer("start_im_id", 0, kMaxImId);
    trial.touch_start_im_id = f.Integer("touch_start_im_id", trial.start_im_id, kMaxImId);
    trial.touch_end_im_id = f.Integer("touch_end_im_id", trial.touch_start_im_id, kMaxImId);
    trial.end_im_id = f.Integer("end_im_id", trial.touch_end_im_id, kMaxImId);
    truth.trials.push_back(trial);
  }

  const json& frames_json = top.Array("frames");
  truth.frames.reserve(frames_json.size());
  for (std::size_t i = 0; i < frames_json.size(); ++i) {
    const std::string field = "frames[" + std::to_string(i) + "]";
    if (!frames_json[i].is_object()) throw FieldError(file, field, "expected an object");
    const JsonFields f(file, frames_json[i], field);
    TouchTruthFrame frame;
    frame.im_id = f.Integer("im_id", 0, kMaxImId);
    if (!truth.frames.empty() && frame.im_id <= truth.frames.back().im_id) {
      throw FieldError(file, f.Name("im_id"), std::to_string(frame.im_id) + " is not after the previous frame's " +
                                                 std::to_string(truth.frames.back().im_id) + "; expected increasing im_ids");
    }
    frame.timestamp_s = f.Number("timestamp_s", " (s)");
    frame.touching = f.Bool("touching");
    frame.hovering = f.Bool("hovering");
    frame.instructed_zone_id = f.Int("instructed_zone", kNoZone, kMaxInt);
    CheckZoneId(file, truth.zones, f, "instructed_zone", frame.instructed_zone_id);
    frame.touched_zone_id = f.Int("touched_zone", kNoZone, kMaxInt);
    CheckZoneId(file, truth.zones, f, "touched_zone", frame.touched_zone_id);
    frame.trial_index = f.Int("trial", -1, kMaxInt);
    const std::string contact_expected = "an array of 3 finite numbers (mm), or null when not touching";
    const json& contact = f.Get("contact_model_mm", contact_expected.c_str());
    if (!contact.is_null()) frame.contact_model_m = f.VectorFrom(contact, "contact_model_mm", kMetresPerMm, contact_expected);
    if (frame.touching && !frame.contact_model_m) {
      throw FieldError(file, f.Name("contact_model_mm"), "null in a touching frame; expected the contact point (mm)");
    }
    frame.fingertip_centre_model_m = f.Vector("fingertip_centre_model_mm", kMetresPerMm, " (mm)");
    frame.fingertip_tip_model_m = f.Vector("fingertip_tip_model_mm", kMetresPerMm, " (mm)");
    frame.fingertip_centre_camera_m = f.Vector("fingertip_centre_camera_mm", kMetresPerMm, " (mm)");
    frame.fingertip_tip_camera_m = f.Vector("fingertip_tip_camera_mm", kMetresPerMm, " (mm)");
    frame.fingertip_distance_m = f.Mm("fingertip_distance_mm");
    truth.frames.push_back(std::move(frame));
  }
  return truth;
}

}  // namespace touchtrack
