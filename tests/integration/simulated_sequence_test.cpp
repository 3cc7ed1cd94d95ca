// The simulator's output survives the BOP writer and reader unchanged: depth, colour and
// ground truth, and the static scene puts the object on the table in front of the camera.
#include <gtest/gtest.h>

#include "test_paths.h"
#include "touchtrack/io/sequence.h"
#include "touchtrack/sim/frame_simulator.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/static_scene.h"

namespace touchtrack {
namespace {

TEST(SimulatedSequenceTest, FramesAndTruthRoundTripThroughBop) {
  const Mesh mug = MakeMug();
  StaticSceneParams scene_params;
  scene_params.n_frames = 3;
  const StaticScene scene = MakeStaticScene(mug, scene_params);
  const KinectSensorParams sensor;  // the full sensor model
  FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{}, sensor);
  const SceneObject object{&mug, scene.camera_T_model, Rgb8{}, 1};

  const std::filesystem::path folder = testing::ScratchDir("simulated-sequence") / "scene";
  std::vector<RgbdFrame> written;
  {
    BopSceneWriter writer(folder);
    for (int index = 0; index < scene_params.n_frames; ++index) {
      written.push_back(simulator.Simulate({object}, {scene.table}, index, index / 30.0));
      writer.Write(written.back(), {GroundTruthPose{1, scene.camera_T_model}});
    }
    writer.Finish();
  }
  const std::unique_ptr<SequenceReader> reader = OpenSequence(folder);
  ASSERT_EQ(reader->size(), written.size());
  for (std::size_t i = 0; i < written.size(); ++i) {
    const RgbdFrame read = reader->ReadFrame(i);
    EXPECT_EQ(read.depth, written[i].depth) << "frame " << i;
    EXPECT_EQ(read.color, written[i].color) << "frame " << i;
    EXPECT_EQ(read.intrinsics, written[i].intrinsics);
    const std::vector<GroundTruthPose> truth = reader->ObjectGroundTruth(i);
    ASSERT_EQ(truth.size(), 1U);
    EXPECT_LT((truth[0].camera_T_model.matrix() - scene.camera_T_model.matrix()).cwiseAbs().maxCoeff(), 1e-6F);
  }
  // Noise differs from frame to frame; the scene does not.
  EXPECT_NE(written[0].depth, written[1].depth);
}

TEST(SimulatedSequenceTest, StaticSceneStandsTheObjectOnTheTableInView) {
  const Mesh mug = MakeMug();
  const StaticScene scene = MakeStaticScene(mug, StaticSceneParams{});
  const CameraIntrinsics camera = CameraIntrinsics::KinectV1();
  const AxisAlignedBox box = BoundingBox(mug.vertices);
  // The model's bottom lies on the table plane: n · p = d for the lowest vertices.
  float lowest_gap_m = 1e9F;
  for (const Eigen::Vector3f& p_model : mug.vertices) {
    const Eigen::Vector3f p_camera = scene.camera_T_model * p_model;
    const float gap_m = scene.table.n_camera.dot(p_camera) - scene.table.d_m;
    EXPECT_GT(gap_m, -1e-5F);  // nothing below the table
    lowest_gap_m = std::min(lowest_gap_m, gap_m);
    const Eigen::Vector2f uv = camera.Project(p_camera);
    EXPECT_TRUE(camera.Contains(static_cast<int>(uv.x()), static_cast<int>(uv.y())));
  }
  EXPECT_LT(lowest_gap_m, 1e-5F);
  // The camera sits above the table, on the side its normal points to.
  EXPECT_NEAR(-scene.table.d_m, StaticSceneParams{}.camera_height_m, 1e-5F);  // -d is the camera height
  EXPECT_GT(box.Size().z(), 0.0F);
}

}  // namespace
}  // namespace touchtrack
