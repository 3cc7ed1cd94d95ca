// The web viewer's server (web/viewer_server.h) and messages: snapshots published without
// waiting for a page, the command queue, the endpoints as a client sees them, and bad
// commands answered 400 with a message.
#include "touchtrack/web/viewer_server.h"

#include <chrono>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "test_paths.h"
#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

// A web folder of our own: a page and a stand-in three.js, so the test needs no npm.
std::filesystem::path MakeWebDir(const std::string& name) {
  const std::filesystem::path dir = testing::ScratchDir(name);
  std::filesystem::create_directories(dir / "node_modules/three/build");
  std::ofstream(dir / "index.html") << "<!doctype html><title>viewer</title>";
  std::ofstream(dir / "node_modules/three/build/three.module.js") << "export const REVISION = 'test';\n";
  return dir;
}

ViewerServerParams Params(const std::filesystem::path& dir) {
  ViewerServerParams params;
  params.web_dir = dir;
  return params;
}

TEST(ViewerServer, ServesThePageVendorAndJsonOnLoopback) {
  ViewerServer server(Params(MakeWebDir("viewer_serves")));
  ASSERT_GT(server.port(), 0);
  EXPECT_EQ(server.url(), "http://127.0.0.1:" + std::to_string(server.port()) + "/");
  server.SetJson("/api/info", R"({"mode":"live"})");
  httplib::Client client("127.0.0.1", server.port());
  const auto page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("<title>viewer</title>"), std::string::npos);
  const auto three = client.Get("/vendor/three.module.js");
  ASSERT_TRUE(three);
  EXPECT_EQ(three->status, 200);
  EXPECT_NE(three->body.find("REVISION"), std::string::npos);
  const auto info = client.Get("/api/info");
  ASSERT_TRUE(info);
  EXPECT_EQ(nlohmann::json::parse(info->body)["mode"], "live");
  const auto missing = client.Get("/api/nothing");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
}

TEST(ViewerServer, QueuesCommandsForTheFrameLoop) {
  ViewerServer server(Params(MakeWebDir("viewer_commands")));
  httplib::Client client("127.0.0.1", server.port());
  const auto track = client.Post("/api/command", R"({"type":"track"})", "application/json");
  ASSERT_TRUE(track);
  EXPECT_EQ(track->status, 200);
  const auto plane = client.Post("/api/command", R"({"type":"set_plane","points_camera_m":[[0,0.3,1],[0.2,0.3,1],[0,0.3,1.4]]})",
                                 "application/json");
  ASSERT_TRUE(plane);
  EXPECT_EQ(plane->status, 200);
  const std::vector<ViewerCommand> commands = server.DrainCommands();
  ASSERT_EQ(commands.size(), 2U);
  EXPECT_EQ(commands[0].type, ViewerCommandType::kTrack);
  EXPECT_EQ(commands[1].type, ViewerCommandType::kSetPlane);
  ASSERT_TRUE(commands[1].plane_camera);
  // y = 0.3 m is the floor below the camera: the normal points up (−y) towards the camera.
  EXPECT_NEAR(commands[1].plane_camera->n_camera.y(), -1.0F, 1e-5F);
  EXPECT_NEAR(commands[1].plane_camera->d_m, -0.3F, 1e-5F);
  EXPECT_TRUE(server.DrainCommands().empty());
  EXPECT_EQ(server.stats().n_commands, 2U);
}

TEST(ViewerServer, BadCommandsAre400WithAMessage) {
  ViewerServer server(Params(MakeWebDir("viewer_bad")));
  server.SetCommandCheck([](const ViewerCommand& c) {
    if (c.type == ViewerCommandType::kSetParams) throw Error("set_params: detect.nope: unknown parameter");
  });
  httplib::Client client("127.0.0.1", server.port());
  for (const std::string& body : {std::string("not json"), std::string(R"({"type":"fly"})"), std::string(R"({"kind":"track"})"),
                                 std::string(R"({"type":"set_plane","points_camera_m":[[0,0,1],[0,0,1],[1,0,1]]})"),
                                 std::string(R"({"type":"set_plane","points_camera_m":[[0,0,1],[1,0,1],[2,0,1]]})"),
                                 std::string(R"({"type":"set_params","settings":{"detect.nope":1}})")}) {
    const auto res = client.Post("/api/command", body, "application/json");
    ASSERT_TRUE(res) << body;
    EXPECT_EQ(res->status, 400) << body;
    const nlohmann::json answer = nlohmann::json::parse(res->body);
    ASSERT_TRUE(answer.contains("error")) << body;
    EXPECT_FALSE(answer["error"].get<std::string>().empty());
  }
  EXPECT_TRUE(server.DrainCommands().empty());
}

TEST(ViewerServer, PublishingNeverWaitsForAStream) {
  ViewerServerParams params = Params(MakeWebDir("viewer_publish"));
  params.max_rate_hz = 20.0;
  ViewerServer server(params);
  std::atomic<int> n_frames{0};
  std::atomic<bool> stop{false};
  // A page that reads the stream slowly: the publisher must not feel it.
  std::thread page([&] {
    httplib::Client client("127.0.0.1", server.port());
    client.set_read_timeout(5, 0);
    client.Get("/api/events", [&](const char* data, std::size_t n) {
      const std::string chunk(data, n);
      for (std::size_t at = chunk.find("event: frame"); at != std::string::npos; at = chunk.find("event: frame", at + 1)) ++n_frames;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      return !stop.load();
    });
  });
  const std::string snapshot(40000, 'x');  // the size of a real one, with its cloud
  double max_us = 0.0;
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < std::chrono::milliseconds(1500)) {
    const auto t0 = std::chrono::steady_clock::now();
    server.Publish("{\"s\":\"" + snapshot + "\"}");
    max_us = std::max(max_us, std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    std::this_thread::sleep_for(std::chrono::microseconds(500));  // a frame loop at ~2000 Hz
  }
  stop.store(true);
  server.Publish("{}");
  page.join();
  const ViewerStreamStats stats = server.stats();
  // Had Publish waited for the 20 Hz stream, 30 at most. 10× that, not the ~3000 of an idle
  // Release build: under ASan on a loaded machine each 40 kB publish is slow (738 seen).
  EXPECT_GT(stats.n_published, 300U);
  EXPECT_GE(n_frames.load(), 5);
  EXPECT_LE(stats.n_sent, 40U);  // at most 20 a second
  EXPECT_GT(stats.n_dropped, stats.n_sent);
  EXPECT_LT(max_us, 250000.0);  // a mutex and a pointer swap, never a send (generous: a loaded machine preempts)
}

TEST(ViewerMessages, SnapshotCarriesADecimatedCloudAndThePose) {
  RgbdFrame frame;
  frame.depth = DepthImage(640, 480, 1000);  // a wall 1 m away
  frame.frame_index = 7;
  FrameResult result;
  result.frame_index = 7;
  ObjectTrack object;
  object.id = 1;
  object.name = "mug";
  object.track.valid = true;
  object.track.state = TrackState::kTracking;
  object.track.camera_T_model = Pose::Identity();
  object.track.camera_T_model.translation() = Eigen::Vector3f(0.1F, 0.0F, 1.0F);
  result.objects.push_back(object);
  const std::vector<const ZoneSet*> zones = {nullptr};
  ViewerSnapshot snapshot;
  snapshot.frame = &frame;
  snapshot.result = &result;
  snapshot.zones = &zones;
  snapshot.state = "tracking";
  const nlohmann::json json = nlohmann::json::parse(SnapshotJson(snapshot, CloudParams{6000}));
  EXPECT_EQ(json["frame"], 7);
  EXPECT_LE(json["cloud"]["n"].get<int>(), 6000);
  EXPECT_GT(json["cloud"]["n"].get<int>(), 3000);
  EXPECT_EQ(json["cloud"]["xyz_mm"].get<std::string>().size() % 4, 0U);
  const nlohmann::json& o = json["objects"][0];
  EXPECT_EQ(o["state"], "tracking");
  // The thesis' space: Y up, Z towards the back: (100, 0, -1000) mm.
  EXPECT_NEAR(o["translation_mm"][0].get<double>(), 100.0, 1e-3);
  EXPECT_NEAR(o["translation_mm"][2].get<double>(), -1000.0, 1e-3);
  EXPECT_NEAR(o["camera_T_model"][14].get<double>(), 1.0, 1e-6);  // column-major: t_z
}

TEST(ViewerMessages, ServeAddressAndPlaneFromPoints) {
  EXPECT_EQ(ParseServeAddress("0", "--serve").host, "127.0.0.1");
  EXPECT_EQ(ParseServeAddress("0.0.0.0:8080", "--serve").port, 8080);
  EXPECT_THROW((void)ParseServeAddress("localhost:http", "--serve"), Error);
  EXPECT_THROW((void)ParseServeAddress("70000", "--serve"), Error);
  const Plane plane = PlaneFromPoints({Eigen::Vector3f(0, 0.5F, 1), Eigen::Vector3f(0, 0.5F, 2), Eigen::Vector3f(1, 0.5F, 1)});
  EXPECT_LT(plane.d_m, 0.0F);
  EXPECT_GT(plane.SignedDistanceM(Eigen::Vector3f::Zero()), 0.0F);
}

}  // namespace
}  // namespace touchtrack
