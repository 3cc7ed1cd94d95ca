// The outputs as a receiving program sees them: a real OSC server (liblo, on loopback)
// receives one frame's TUIO 2.0 bundle, poses, gestures and actions, and every field is
// checked; the event log's lines are parsed back.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "osc_receiver.h"
#include "test_paths.h"
#include "touchtrack/core/error.h"
#include "touchtrack/output/event_output.h"
#include "touchtrack/output/json_lines.h"

namespace touchtrack {
namespace {

const testing::OscMessage* Find(const std::vector<testing::OscMessage>& messages, const std::string& path) {
  for (const testing::OscMessage& m : messages) {
    if (m.path == path) return &m;
  }
  return nullptr;
}

// One frame: the mug tracked 1 m ahead, turned 90° about the camera's y axis, touched on
// zone 2 at a point 40 mm along its model x; a rotate gesture mapped to volume_up.
struct Scene {
  FrameResult frame;
  ZoneSet zones{{Zone{2, "zone 2", SphereZone{Eigen::Vector3f(0.04F, 0.0F, 0.05F), 0.02F}}}};
  ActionMap actions{{ActionRule{GestureType::kRotate, -1, std::string("mug"), std::nullopt, "volume_up"}}};
  Pose camera_T_model = Pose::Identity();

  Scene() {
    camera_T_model.linear() = Eigen::AngleAxisf(1.5707964F, Eigen::Vector3f::UnitY()).toRotationMatrix();
    camera_T_model.translation() = Eigen::Vector3f(0.0F, 0.0F, 1.0F);
    frame.frame_index = 42;
    frame.timestamp_s = 1.4;
    ObjectTrack object;
    object.id = 1;
    object.name = "mug";
    object.track.valid = true;
    object.track.state = TrackState::kTracking;
    object.track.quality = 0.9F;
    object.track.camera_T_model = camera_T_model;
    TouchResult touch;
    touch.valid = true;
    touch.touching = true;
    touch.zone_id = 2;
    touch.contact_model_m = Eigen::Vector3f(0.04F, 0.0F, 0.05F);
    touch.fingertip_camera_m = camera_T_model * Eigen::Vector3f(0.05F, 0.0F, 0.05F);
    object.touch = touch;
    GestureEvent rotate;
    rotate.type = GestureType::kRotate;
    rotate.direction = -1;
    rotate.angle_deg = 15.0F;
    GestureEvent down;
    down.type = GestureType::kTouchDown;
    down.zone_id = 2;
    down.contact_model_m = *touch.contact_model_m;
    object.gestures = {rotate, down};
    frame.objects.push_back(object);
  }
};

TEST(OscOutputTest, ARealReceiverGetsTheTuioBundlePosesGesturesAndActions) {
  testing::OscReceiver receiver;
  const Scene scene;
  const std::vector<Pose> last(1, scene.camera_T_model);
  const std::vector<NamedGesture> gestures = NameGestures(scene.frame, {&scene.zones}, scene.actions, last);
  ASSERT_EQ(gestures.size(), 2U);
  EXPECT_EQ(gestures[0].actions, std::vector<std::string>{"volume_up"});
  EXPECT_EQ(gestures[1].zone, "zone 2");

  OscOutput osc(std::to_string(receiver.port()), OscParams{}, OutputFrame::kThesis);
  osc.Send(scene.frame, CameraIntrinsics::KinectV1(), gestures);
  // frm, t3d, p3d, alv, pose, 2 gestures, 1 action
  const std::vector<testing::OscMessage> got = receiver.WaitFor(8);
  ASSERT_EQ(got.size(), 8U);
  EXPECT_EQ(osc.n_send_errors(), 0U);

  const testing::OscMessage* frm = Find(got, "/tuio2/frm");
  ASSERT_NE(frm, nullptr);
  EXPECT_EQ(frm->types, "itis");
  EXPECT_EQ(frm->numbers[0], 42);
  EXPECT_EQ(static_cast<int>(frm->numbers[2]), (640 << 16) | 480);
  EXPECT_EQ(frm->strings[0], "touchtrack");

  const testing::OscMessage* t3d = Find(got, "/tuio2/t3d");
  ASSERT_NE(t3d, nullptr);
  EXPECT_EQ(t3d->types, "iiifffffff");
  const int object_session = static_cast<int>(t3d->numbers[0]);
  EXPECT_GT(object_session, 0);
  EXPECT_EQ(t3d->numbers[1], 1 << 16);
  EXPECT_EQ(t3d->numbers[2], 1);
  EXPECT_NEAR(t3d->numbers[3], 319.5 / 640.0, 1e-4);  // the image centre (Kinect v1 cx)
  EXPECT_NEAR(t3d->numbers[4], 239.5 / 480.0, 1e-4);
  EXPECT_NEAR(t3d->numbers[5], (1.0 - 0.4) / 3.6, 1e-5);
  EXPECT_NEAR(t3d->numbers[6], 1.5707964, 1e-4);  // angle and axis: 90° about +y
  EXPECT_NEAR(t3d->numbers[8], 1.0, 1e-4);

  const testing::OscMessage* p3d = Find(got, "/tuio2/p3d");
  ASSERT_NE(p3d, nullptr);
  EXPECT_EQ(p3d->types, "iiifffffff");
  const int touch_session = static_cast<int>(p3d->numbers[0]);
  EXPECT_NE(touch_session, object_session);
  EXPECT_EQ(p3d->numbers[1], 1 << 16);
  EXPECT_EQ(p3d->numbers[2], 2);  // the zone
  // The contact: model (0.04, 0, 0.05) → camera (0.05, 0, 0.96).
  EXPECT_NEAR(p3d->numbers[3], (CameraIntrinsics::KinectV1().fx_px * 0.05 / 0.96 + 319.5) / 640.0, 1e-3);
  EXPECT_NEAR(p3d->numbers[5], (0.96 - 0.4) / 3.6, 1e-4);
  EXPECT_NEAR(p3d->numbers[8], -1.0, 1e-4);  // towards the fingertip: model +x is camera −z

  const testing::OscMessage* alv = Find(got, "/tuio2/alv");
  ASSERT_NE(alv, nullptr);
  EXPECT_EQ(alv->numbers, (std::vector<double>{static_cast<double>(object_session), static_cast<double>(touch_session)}));

  const testing::OscMessage* pose = Find(got, "/touchtrack/pose");
  ASSERT_NE(pose, nullptr);
  EXPECT_EQ(pose->types, "isffffffff");
  EXPECT_EQ(pose->strings[0], "mug");
  EXPECT_NEAR(pose->numbers[3], -1000.0, 1e-3);  // thesis space: z = −1000 mm
  EXPECT_NEAR(pose->numbers[8], 0.9, 1e-6);       // quality

  std::vector<const testing::OscMessage*> gesture_messages;
  for (const testing::OscMessage& m : got) {
    if (m.path == "/touchtrack/gesture") gesture_messages.push_back(&m);
  }
  ASSERT_EQ(gesture_messages.size(), 2U);
  EXPECT_EQ(gesture_messages[0]->types, "sisifs");
  EXPECT_EQ(gesture_messages[0]->strings, (std::vector<std::string>{"rotate", "mug", ""}));
  EXPECT_EQ(gesture_messages[0]->numbers, (std::vector<double>{1.0, -1.0, 15.0}));
  EXPECT_EQ(gesture_messages[1]->strings, (std::vector<std::string>{"touch_down", "mug", "zone 2"}));

  const testing::OscMessage* action = Find(got, "/touchtrack/action");
  ASSERT_NE(action, nullptr);
  EXPECT_EQ(action->types, "ssiss");
  EXPECT_EQ(action->strings, (std::vector<std::string>{"volume_up", "rotate", "mug", ""}));
  EXPECT_EQ(action->numbers, std::vector<double>{1.0});
}

TEST(OscOutputTest, ABadAddressIsAnErrorNamingIt) {
  for (const std::string bad : {"localhost:", "host:port", "127.0.0.1:70000", ""}) {
    try {
      OscOutput osc(bad, OscParams{}, OutputFrame::kThesis);
      ADD_FAILURE() << "no error for '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("--osc: '" + bad + "'"), std::string::npos) << e.what();
    }
  }
}

TEST(EventLogTest, WritesAVersionedHeaderAndOneLinePerGestureInTheOutputSpace) {
  const std::filesystem::path dir = testing::ScratchDir("event-log");
  const Scene scene;
  const std::vector<Pose> last(1, scene.camera_T_model);
  {
    EventLog log(dir / "events.jsonl", OutputFrame::kThesis);
    log.Write(scene.frame.frame_index, scene.frame.timestamp_s, NameGestures(scene.frame, {&scene.zones}, scene.actions, last));
  }
  std::ifstream in(dir / "events.jsonl");
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(lines.size(), 3U);
  EXPECT_EQ(lines[0].at("format"), "touchtrack-events");
  EXPECT_EQ(lines[0].at("version"), 1);
  EXPECT_EQ(lines[0].at("space"), "thesis");
  EXPECT_EQ(lines[0].at("length_unit"), "mm");
  EXPECT_EQ(lines[1].at("frame"), 42);
  EXPECT_EQ(lines[1].at("gesture"), "rotate");
  EXPECT_EQ(lines[1].at("direction"), "clockwise");
  EXPECT_EQ(lines[1].at("actions"), nlohmann::json::array({"volume_up"}));
  EXPECT_EQ(lines[2].at("gesture"), "touch_down");
  EXPECT_EQ(lines[2].at("zone"), "zone 2");
  // The contact in the thesis' space: camera (0.05, 0, 0.96) m → (50, 0, −960) mm.
  EXPECT_NEAR(lines[2]["contact_mm"][0].get<double>(), 50.0, 1e-3);
  EXPECT_NEAR(lines[2]["contact_mm"][2].get<double>(), -960.0, 1e-3);
  EXPECT_THROW(EventLog(dir / "missing-folder" / "events.jsonl", OutputFrame::kThesis), Error);
}

// Every line is on disk as soon as it is written (a run stopped at any moment keeps them);
// a file closed before its first line stays (the event log: an empty record is a record)
// or, asked to, is removed (track's --out: a run that stopped on a bad argument leaves no
// empty file to block the next); an unwritable path fails up front, naming it.
TEST(JsonLinesFileTest, WritesEachLineAtOnceAndRemovesAnUnwrittenFileOnlyWhenAsked) {
  const std::filesystem::path dir = testing::ScratchDir("json-lines");
  const std::filesystem::path file = dir / "out.jsonl";
  {
    JsonLinesFile lines(file, JsonLinesFile::IfUnwritten::kRemove);
    ASSERT_TRUE(std::filesystem::exists(file)) << "created up front";
    lines.Write(R"({"frame":0})");
    std::ifstream in(file);
    std::string first;
    ASSERT_TRUE(std::getline(in, first));
    EXPECT_EQ(first, R"({"frame":0})") << "flushed as written";
    lines.Write(R"({"frame":1})");
  }
  {
    std::ifstream in(file);
    std::vector<std::string> read;
    for (std::string line; std::getline(in, line);) read.push_back(line);
    EXPECT_EQ(read, (std::vector<std::string>{R"({"frame":0})", R"({"frame":1})"})) << "written: kept";
  }
  { const JsonLinesFile unwritten(file, JsonLinesFile::IfUnwritten::kRemove); }
  EXPECT_FALSE(std::filesystem::exists(file)) << "closed before its first line: removed";
  { const JsonLinesFile unwritten(file); }
  EXPECT_TRUE(std::filesystem::exists(file)) << "kept by default";
  EXPECT_EQ(std::filesystem::file_size(file), 0U);
  try {
    const JsonLinesFile bad(dir / "missing-folder" / "out.jsonl");
    ADD_FAILURE() << "no error for an unwritable path";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("missing-folder/out.jsonl"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace touchtrack
