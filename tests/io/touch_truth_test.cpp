// touch_gt.json: a written file reads back as what was written (every field, every zone
// shape), and malformed files give one-line errors naming the file and the field, verbatim.
#include "touchtrack/io/touch_truth.h"

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_paths.h"
#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;

std::string ErrorMessage(const std::function<void()>& action) {
  try {
    action();
  } catch (const Error& error) {
    return error.what();
  }
  return "<no touchtrack::Error thrown>";
}

std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void WriteText(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

// Replaces the first occurrence of `from` (which must occur) in the file.
void Edit(const fs::path& file, const std::string& from, const std::string& to) {
  std::string text = ReadText(file);
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  WriteText(file, text);
}

Eigen::Vector3f Vec(float x, float y, float z) {
  Eigen::Vector3f v;
  v.x() = x;
  v.y() = y;
  v.z() = z;
  return v;
}

TouchTruth SampleTruth() {
  TouchTruth truth;
  truth.participant = 3;
  truth.n_zones = 2;
  truth.description = "touch study: participant 3, 2 zones";
  truth.finger_radius_m = 0.0083F;
  truth.hover_height_m = 0.0127F;
  CylinderSectorZone sector;
  sector.angle_min_rad = -2.82F;
  sector.angle_max_rad = -1.57F;
  sector.height_min_m = 0.0075F;
  sector.height_max_m = 0.0875F;
  sector.radius_min_m = 0.036F;
  sector.radius_max_m = 0.06F;
  CylinderSectorZone right = sector;
  right.angle_min_rad = -1.57F;
  right.angle_max_rad = -0.32F;
  truth.zones = ZoneSet({{1, "zone 1", sector},
                         {2, "zone 2", right},
                         {5, "lid", SphereZone{Vec(0.0F, 0.0F, 0.1F), 0.03F}},
                         {6, "base", BoxZone{Vec(-0.04F, -0.04F, 0.0F), Vec(0.04F, 0.04F, 0.005F)}}});
  truth.trials.push_back({0, 2, Vec(0.0123F, -0.0381F, 0.05F), true, 3, 10, 160, 190});
  for (int i = 0; i < 4; ++i) {
    TouchTruthFrame frame;
    frame.im_id = i;
    frame.timestamp_s = i / 30.0;
    frame.touching = i == 2;
    frame.hovering = i == 1;
    frame.instructed_zone_id = i == 0 ? kNoZone : 2;
    frame.touched_zone_id = i == 2 ? 2 : kNoZone;
    frame.trial_index = i == 0 ? -1 : 0;
    if (frame.touching) frame.contact_model_m = Vec(0.0123F, -0.0381F, 0.05F);
    frame.fingertip_centre_model_m = Vec(0.0149F + 0.001F * static_cast<float>(i), -0.0460F, 0.05F);
    frame.fingertip_tip_model_m = Vec(0.0141F, -0.0382F, 0.0511F);
    frame.fingertip_centre_camera_m = Vec(-0.0149F, 0.0021F, 0.9541F);
    frame.fingertip_tip_camera_m = Vec(-0.0141F, 0.0019F, 0.9463F);
    frame.fingertip_distance_m = i == 2 ? 0.0F : 0.0127F * static_cast<float>(i);
    truth.frames.push_back(frame);
  }
  return truth;
}

void ExpectSameShape(const ZoneShape& a, const ZoneShape& b) {
  ASSERT_EQ(a.index(), b.index());
  if (const auto* box = std::get_if<BoxZone>(&a)) {
    EXPECT_EQ(box->min_m, std::get<BoxZone>(b).min_m);
    EXPECT_EQ(box->max_m, std::get<BoxZone>(b).max_m);
  } else if (const auto* sphere = std::get_if<SphereZone>(&a)) {
    EXPECT_EQ(sphere->centre_m, std::get<SphereZone>(b).centre_m);
    EXPECT_EQ(sphere->radius_m, std::get<SphereZone>(b).radius_m);
  } else {
    const auto& s = std::get<CylinderSectorZone>(a);
    const auto& t = std::get<CylinderSectorZone>(b);
    EXPECT_EQ(s.axis_point_m, t.axis_point_m);
    EXPECT_EQ(s.axis_direction, t.axis_direction);
    EXPECT_EQ(s.reference_direction, t.reference_direction);
    EXPECT_EQ(s.angle_min_rad, t.angle_min_rad);
    EXPECT_EQ(s.angle_max_rad, t.angle_max_rad);
    EXPECT_EQ(s.height_min_m, t.height_min_m);
    EXPECT_EQ(s.height_max_m, t.height_max_m);
    EXPECT_EQ(s.radius_min_m, t.radius_min_m);
    EXPECT_EQ(s.radius_max_m, t.radius_max_m);
  }
}

TEST(TouchTruthTest, RoundTripKeepsEveryField) {
  const fs::path file = ScratchDir("touch_truth_round_trip") / "touch_gt.json";
  const TouchTruth written = SampleTruth();
  WriteTouchTruth(file, written);
  EXPECT_FALSE(fs::exists(file.string() + ".tmp"));
  const std::string text = ReadText(file);
  EXPECT_NE(text.find("\"format\": \"touchtrack-touch-gt\""), std::string::npos);
  EXPECT_NE(text.find("\"finger_radius_mm\": 8.3,"), std::string::npos);  // mm, shortest decimals
  EXPECT_NE(text.find("\"contact_model_mm\":null"), std::string::npos);

  const TouchTruth read = ReadTouchTruth(file);
  EXPECT_EQ(read.participant, written.participant);
  EXPECT_EQ(read.n_zones, written.n_zones);
  EXPECT_EQ(read.description, written.description);
  EXPECT_EQ(read.finger_radius_m, written.finger_radius_m);
  EXPECT_EQ(read.hover_height_m, written.hover_height_m);
  ASSERT_EQ(read.zones.size(), written.zones.size());
  for (std::size_t i = 0; i < read.zones.size(); ++i) {
    EXPECT_EQ(read.zones.zones()[i].id, written.zones.zones()[i].id);
    EXPECT_EQ(read.zones.zones()[i].name, written.zones.zones()[i].name);
    ExpectSameShape(read.zones.zones()[i].shape, written.zones.zones()[i].shape);
  }
  ASSERT_EQ(read.trials.size(), 1U);
  const TouchTrial& trial = read.trials.front();
  EXPECT_EQ(trial.trial_index, 0);
  EXPECT_EQ(trial.zone_id, 2);
  EXPECT_EQ(trial.contact_model_m, written.trials.front().contact_model_m);
  EXPECT_TRUE(trial.hovers);
  EXPECT_EQ(trial.start_im_id, 3);
  EXPECT_EQ(trial.touch_start_im_id, 10);
  EXPECT_EQ(trial.touch_end_im_id, 160);
  EXPECT_EQ(trial.end_im_id, 190);
  ASSERT_EQ(read.frames.size(), written.frames.size());
  for (std::size_t i = 0; i < read.frames.size(); ++i) {
    const TouchTruthFrame& a = read.frames[i];
    const TouchTruthFrame& b = written.frames[i];
    EXPECT_EQ(a.im_id, b.im_id);
    EXPECT_DOUBLE_EQ(a.timestamp_s, b.timestamp_s);
    EXPECT_EQ(a.touching, b.touching);
    EXPECT_EQ(a.hovering, b.hovering);
    EXPECT_EQ(a.instructed_zone_id, b.instructed_zone_id);
    EXPECT_EQ(a.touched_zone_id, b.touched_zone_id);
    EXPECT_EQ(a.trial_index, b.trial_index);
    EXPECT_EQ(a.contact_model_m.has_value(), b.contact_model_m.has_value());
    if (a.contact_model_m && b.contact_model_m) {
      EXPECT_EQ(*a.contact_model_m, *b.contact_model_m);
    }
    EXPECT_EQ(a.fingertip_centre_model_m, b.fingertip_centre_model_m);
    EXPECT_EQ(a.fingertip_tip_model_m, b.fingertip_tip_model_m);
    EXPECT_EQ(a.fingertip_centre_camera_m, b.fingertip_centre_camera_m);
    EXPECT_EQ(a.fingertip_tip_camera_m, b.fingertip_tip_camera_m);
    EXPECT_EQ(a.fingertip_distance_m, b.fingertip_distance_m);
  }
}

TEST(TouchTruthTest, MalformedFilesNameFileAndField) {
  const fs::path folder = ScratchDir("touch_truth_errors");
  const fs::path file = folder / "touch_gt.json";
  const std::string f = file.string();
  const auto error_after = [&](const std::string& from, const std::string& to) {
    WriteTouchTruth(file, SampleTruth());
    Edit(file, from, to);
    return ErrorMessage([&] { (void)ReadTouchTruth(file); });
  };
  EXPECT_EQ(ErrorMessage([&] { (void)ReadTouchTruth(folder / "missing.json"); }),
            (folder / "missing.json").string() + ": cannot open the file for reading");
  EXPECT_EQ(error_after("\"format\": \"touchtrack-touch-gt\"", "\"format\": \"bop\""),
            f + ": format: 'bop' is not touch ground truth; expected 'touchtrack-touch-gt'");
  EXPECT_EQ(error_after("\"version\": 1", "\"version\": 2"),
            f + ": version: 2 is newer than this reader; expected at most 1");
  EXPECT_EQ(error_after("\"participant\": 3,", ""), f + ": participant: missing; expected an integer in [0, 2147483647]");
  EXPECT_EQ(error_after("\"finger_radius_mm\": 8.3", "\"finger_radius_mm\": \"8.3\""),
            f + ": finger_radius_mm: expected a finite number (mm)");
  EXPECT_EQ(error_after("\"shape\":\"sphere\"", "\"shape\":\"cone\""),
            f + ": zones[2]: shape: 'cone' is not a zone shape; expected box, sphere or cylinder_sector");
  EXPECT_EQ(error_after("\"radius_mm\":30.0", "\"radius_mm\":-30.0"),
            f + ": zones[2]: radius_m -0.03 is not a length; expected a finite number ≥ 0");
  EXPECT_EQ(error_after("\"id\":5", "\"id\":1"), f + ": zones: zone 1 'lid': id used twice; expected unique zone ids");
  EXPECT_EQ(error_after("\"trial\":0,\"zone\":2", "\"trial\":0,\"zone\":4"),
            f + ": trials[0]: zone: 4 is not a zone of this file; expected -1 or a zone id");
  EXPECT_EQ(error_after("\"touch_end_im_id\":160", "\"touch_end_im_id\":5"),
            f + ": trials[0]: touch_end_im_id: 5 is out of range; expected an integer in [10, 9223372036854775807]");
  EXPECT_EQ(error_after("\"im_id\":2,", "\"im_id\":1,"),
            f + ": frames[2]: im_id: 1 is not after the previous frame's 1; expected increasing im_ids");
  EXPECT_EQ(error_after("\"touching\":false", "\"touching\":0"), f + ": frames[0]: touching: expected true or false");
  EXPECT_EQ(error_after("\"trial\":0,\"contact_model_mm\":[12.3", "\"trial\":0,\"contact_model_mm\":null,\"x\":[12.3"),
            f + ": frames[2]: contact_model_mm: null in a touching frame; expected the contact point (mm)");
  EXPECT_EQ(error_after("\"fingertip_tip_model_mm\":[", "\"fingertip_tip_model_mm\":[1,"),
            f + ": frames[0]: fingertip_tip_model_mm: expected an array of 3 finite numbers (mm)");
  EXPECT_EQ(error_after("\"instructed_zone\":-1", "\"instructed_zone\":9"),
            f + ": frames[0]: instructed_zone: 9 is not a zone of this file; expected -1 or a zone id");
  WriteText(file, "[1, 2]");
  EXPECT_EQ(ErrorMessage([&] { (void)ReadTouchTruth(file); }), f + ": expected a JSON object (touchtrack-touch-gt)");
}

}  // namespace
}  // namespace touchtrack
