// The touch study: its ground truth against the geometry it renders (the fingertip on the
// tessellated mug when touching, the hover height when hovering), the zone layouts against
// Table 5.1, the trial plan against the protocol (each zone touches_per_zone times in a
// seeded random order, Latin-square condition orders), determinism, what the camera sees
// (every zone, the touching fingertip, most of the mug), and touch_gt.json through WriteScenario.
#include "touchtrack/sim/touch_study.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "point_triangle_distance.h"

#include "test_paths.h"
#include "touchtrack/core/error.h"
#include "touchtrack/io/touch_truth.h"
#include "touchtrack/sim/renderer.h"

namespace touchtrack {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

std::string ErrorMessage(const std::function<void()>& action) {
  try {
    action();
  } catch (const Error& error) {
    return error.what();
  }
  return "<no touchtrack::Error thrown>";
}

using testing::PointTriangleDistance;

// Unsigned distance from a point to the mesh's surface: every triangle, exactly, skipping
// those whose bounding sphere is farther than the best so far.
class MeshDistanceOracle {
 public:
  explicit MeshDistanceOracle(const Mesh& mesh) {
    for (const Eigen::Vector3i& f : mesh.faces) {
      Triangle t;
      for (int k = 0; k < 3; ++k) t.v[static_cast<std::size_t>(k)] = mesh.vertices[static_cast<std::size_t>(f[k])].cast<double>();
      t.centre = (t.v[0] + t.v[1] + t.v[2]) / 3.0;
      t.radius = std::max({(t.v[0] - t.centre).norm(), (t.v[1] - t.centre).norm(), (t.v[2] - t.centre).norm()});
      triangles_.push_back(t);
    }
  }
  [[nodiscard]] double operator()(const Eigen::Vector3f& p_model) const {
    const Eigen::Vector3d p = p_model.cast<double>();
    double best = std::numeric_limits<double>::infinity();
    for (const Triangle& t : triangles_) {
      if ((p - t.centre).norm() - t.radius >= best) continue;
      best = std::min(best, PointTriangleDistance(p, t.v[0], t.v[1], t.v[2]));
    }
    return best;
  }

 private:
  struct Triangle {
    std::array<Eigen::Vector3d, 3> v;
    Eigen::Vector3d centre;
    double radius = 0.0;
  };
  std::vector<Triangle> triangles_;
};

// Small enough to plan and check in well under a second.
TouchStudyParams SmallParams() {
  TouchStudyParams params;
  params.n_participants = 2;
  params.touches_per_zone = 1;
  params.hold_s = 0.2F;
  params.pause_s = 0.2F;
  params.hover_s = 0.2F;
  params.press_s = 0.2F;
  params.hover_probability = 1.0F;
  params.approach_speed_min_m_s = 1.0F;  // short approaches
  params.approach_speed_max_m_s = 1.5F;
  params.seed = 7;
  return params;
}

Pose ModelTHand(const ScenarioFrame& frame) {
  return frame.objects.at(0).camera_T_model.inverse(Eigen::Isometry) * frame.objects.at(1).camera_T_model;
}

TEST(TouchStudyTest, MugDistanceFieldMatchesTheTessellatedMug) {
  const MugParams params;
  const Mesh mug = MakeMug(params);
  const MugDistanceField field(params);
  const MeshDistanceOracle mesh_distance(mug);
  // Points around the cup and by the handle, 1–12 mm off the cup: the analytic distance is the mesh's
  // within its tessellation (chords of 64 segments around the cup, 16 around the handle's tube).
  int n_checked = 0;
  for (int i = 0; i < 24; ++i) {
    const float angle = 2.0F * kPi * static_cast<float>(i) / 24.0F + 0.01F;
    for (const float z : {0.01F, 0.04F, 0.07F, 0.09F}) {
      for (const float out_m : {0.001F, 0.004F, 0.012F}) {
        const Eigen::Vector3f p((0.04F + out_m) * std::cos(angle), (0.04F + out_m) * std::sin(angle), z);
        if (field(p) < 0.0F) continue;  // inside the handle (the mesh's parts overlap there)
        EXPECT_NEAR(field(p), mesh_distance(p), 2e-4) << p.transpose();
        ++n_checked;
      }
    }
  }
  EXPECT_NEAR(field(Eigen::Vector3f(0.0F, 0.0F, 0.12F)), 0.025F, 1e-6F);  // above the rim's centre: the solid cup
  EXPECT_LT(field(Eigen::Vector3f(0.01F, 0.0F, 0.05F)), 0.0F);           // inside
  EXPECT_GT(n_checked, 270);
}

TEST(TouchStudyTest, TouchGroundTruthIsConsistentWithTheRenderedGeometry) {
  TouchStudyParams params = SmallParams();
  params.left_side_share = 0.5F;  // one participant from each side
  const TouchStudyScenario scenario(params, MugParams{}, HandParams{});
  const Mesh& mug = scenario.models().front().mesh_m;
  const MeshDistanceOracle mesh_distance(mug);
  const AxisAlignedBox box = BoundingBox(mug.vertices);
  ASSERT_EQ(scenario.scenes().size(), 8U);
  EXPECT_NE(scenario.participants()[0].on_left, scenario.participants()[1].on_left);
  ScenarioFrame frame;
  int n_touching = 0;
  int n_hovering = 0;
  for (std::size_t scene = 0; scene < scenario.scenes().size(); ++scene) {
    const HandParams& hand = scenario.hand_of(scene);
    const float hover_m = scenario.participant_of(scene).hover_height_m;
    const ZoneSet& zones = scenario.zones_of(scene);
    bool checked_penetration = false;
    for (int i = 0; i < scenario.scenes()[scene].n_frames; ++i) {
      scenario.Frame(scene, i, frame);
      const TouchTruthFrame truth = scenario.TruthFrame(scene, i);
      const Pose model_T_hand = ModelTHand(frame);
      const Eigen::Vector3f centre = FingertipCentre(model_T_hand, hand);
      // The truth's fingertip is the rendered hand's.
      ASSERT_LT((truth.fingertip_centre_model_m - centre).norm(), 1e-5F);
      ASSERT_LT((truth.fingertip_centre_camera_m - frame.objects[1].camera_T_model.translation()).norm(), 1e-5F);
      ASSERT_NEAR((truth.fingertip_tip_model_m - truth.fingertip_centre_model_m).norm(), hand.finger_radius_m, 1e-6F);
      ASSERT_NEAR(SignedDistanceToHand(truth.fingertip_tip_model_m, model_T_hand, hand), 0.0F, 1e-5F);
      if (truth.touching) {
        ++n_touching;
        ASSERT_TRUE(truth.contact_model_m.has_value());
        const Eigen::Vector3f contact = *truth.contact_model_m;
        // The fingertip sphere's surface is within 1 mm of the mug's surface, touching it at the contact.
        EXPECT_NEAR(mesh_distance(centre) - hand.finger_radius_m, 0.0, 0.001) << "scene " << scene << " frame " << i;
        EXPECT_LT(mesh_distance(contact), 1e-4) << "the contact point is not on the mug";
        EXPECT_NEAR(SignedDistanceToHand(contact, model_T_hand, hand), 0.0F, 1e-4F);
        EXPECT_NE(truth.instructed_zone_id, kNoZone);
        EXPECT_EQ(zones.ZoneIdAt(contact), truth.instructed_zone_id);
        EXPECT_EQ(truth.touched_zone_id, truth.instructed_zone_id);
        EXPECT_NEAR(truth.fingertip_distance_m, 0.0F, 1e-4F);
        if (!checked_penetration) {  // the rest of the hand is not inside the mug
          checked_penetration = true;
          float deepest = std::numeric_limits<float>::infinity();
          std::vector<Capsule> capsules = HandCapsules(hand);
          for (Capsule& capsule : capsules) {
            capsule.a_m = model_T_hand * capsule.a_m;
            capsule.b_m = model_T_hand * capsule.b_m;
          }
          for (const Eigen::Vector3f& v : mug.vertices) {
            for (const Capsule& capsule : capsules) deepest = std::min(deepest, SignedDistanceToCapsule(v, capsule));
          }
          EXPECT_GT(deepest, -0.001F) << "scene " << scene << " frame " << i;
        }
      } else {
        EXPECT_FALSE(truth.contact_model_m.has_value());
        EXPECT_EQ(truth.touched_zone_id, kNoZone);
        // Not inside the mug (the brute-force distance only where the mug's bounding box is near).
        const Eigen::Vector3f outside = (box.min - centre).cwiseMax(centre - box.max).cwiseMax(0.0F);
        if (outside.norm() <= hand.finger_radius_m) {
          EXPECT_GT(mesh_distance(centre) - hand.finger_radius_m, 0.0) << "an untouching fingertip inside the mug";
        }
      }
      if (truth.hovering) {
        ++n_hovering;
        EXPECT_FALSE(truth.touching);
        EXPECT_GE(mesh_distance(centre) - hand.finger_radius_m, hover_m - 1e-5) << "scene " << scene << " frame " << i;
        EXPECT_GE(truth.fingertip_distance_m, hover_m - 1e-5F);
      }
      if (truth.trial_index < 0) {
        EXPECT_EQ(truth.instructed_zone_id, kNoZone);
      }
    }
  }
  // 13 touches per participant, 6 frames of holding and of hovering each.
  EXPECT_EQ(n_touching, 2 * 13 * 6);
  EXPECT_EQ(n_hovering, 2 * 13 * 6);
}

TEST(TouchStudyTest, ZoneLayoutsHaveTheSizesOfTable51AndTileTheFacingSide) {
  const MugParams mug;
  const float radius = 0.5F * mug.outer_diameter_m;
  const float facing = -0.5F * kPi;
  const std::map<int, std::array<float, 2>> expected_mm = {{1, {100.0F, 80.0F}}, {2, {50.0F, 80.0F}},
                                                            {4, {50.0F, 40.0F}}, {6, {33.333F, 40.0F}}};
  for (const auto& [n_zones, size_mm] : expected_mm) {
    const ZoneSet zones = MugStudyZones(n_zones, mug, facing);
    ASSERT_EQ(zones.size(), static_cast<std::size_t>(n_zones));
    for (std::size_t k = 0; k < zones.size(); ++k) {
      const Zone& zone = zones.zones()[k];
      EXPECT_EQ(zone.id, static_cast<int>(k) + 1);
      EXPECT_EQ(zone.name, "zone " + std::to_string(k + 1));
      const auto& sector = std::get<CylinderSectorZone>(zone.shape);
      EXPECT_NEAR(1000.0F * radius * (sector.angle_max_rad - sector.angle_min_rad), size_mm[0], 0.01F) << n_zones;
      EXPECT_NEAR(1000.0F * (sector.height_max_m - sector.height_min_m), size_mm[1], 0.01F) << n_zones;
    }
    // On the surface, over the 10 × 8 cm centred on the facing side and on half the height,
    // every point is in exactly one zone; beyond it, in none.
    const float half_angle = 0.05F / radius;
    const float z0 = 0.5F * (mug.height_m - 0.08F);
    for (int i = -5; i <= 125; ++i) {
      const float angle = facing - half_angle + 2.0F * half_angle * (static_cast<float>(i) + 0.37F) / 120.0F;
      for (int j = -5; j <= 85; ++j) {
        const float z = z0 + 0.08F * (static_cast<float>(j) + 0.41F) / 80.0F;
        const Eigen::Vector3f p(radius * std::cos(angle), radius * std::sin(angle), z);
        int n_containing = 0;
        for (const Zone& zone : zones.zones()) n_containing += Contains(zone.shape, p) ? 1 : 0;
        const bool inside = i >= 0 && i < 120 && j >= 0 && j < 80;
        ASSERT_EQ(n_containing, inside ? 1 : 0) << n_zones << " zones, i " << i << " j " << j;
      }
    }
  }
  EXPECT_EQ(ErrorMessage([&] { (void)MugStudyZones(3, mug, facing); }),
            "sim.touch_study: 3 zones is not a layout of the thesis; expected 1, 2, 4 or 6");
  MugParams small = mug;
  small.outer_diameter_m = 0.06F;
  EXPECT_EQ(ErrorMessage([&] { (void)MugStudyZones(2, small, facing); }),
            "sim.touch_study: the mug's half circumference 0.0942478 m is less than the zones' width 0.1 m; expected a "
            "mug at least 0.063662 m across");
}

TEST(TouchStudyTest, ZonesAreNumberedLeftToRightTopToBottomAsTheCameraSeesThem) {
  TouchStudyParams params = SmallParams();
  params.n_participants = 1;
  const TouchStudyScenario scenario(params, MugParams{}, HandParams{});
  ScenarioFrame frame;
  const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  for (std::size_t scene = 0; scene < scenario.scenes().size(); ++scene) {
    scenario.Frame(scene, 0, frame);
    const Pose& camera_T_model = frame.objects[0].camera_T_model;
    std::vector<Eigen::Vector2f> centres;
    for (const Zone& zone : scenario.zones_of(scene).zones()) {
      const auto& s = std::get<CylinderSectorZone>(zone.shape);
      const Eigen::Vector3f centre = s.PointAt(0.5F * (s.angle_min_rad + s.angle_max_rad),
                                               0.5F * (s.height_min_m + s.height_max_m), 0.04F);
      centres.push_back(intrinsics.Project(camera_T_model * centre));
    }
    const int n_zones = scenario.n_zones_of(scene);
    const int n_columns = n_zones == 1 ? 1 : n_zones == 6 ? 3 : 2;
    for (std::size_t a = 0; a < centres.size(); ++a) {
      for (std::size_t b = a + 1; b < centres.size(); ++b) {
        const bool same_row = static_cast<int>(a) / n_columns == static_cast<int>(b) / n_columns;
        if (same_row) {
          EXPECT_LT(centres[a].x(), centres[b].x()) << "zones " << a + 1 << ", " << b + 1;
        } else {
          EXPECT_LT(centres[a].y(), centres[b].y()) << "zones " << a + 1 << ", " << b + 1;  // image y is down
        }
      }
    }
  }
}

TEST(TouchStudyTest, EachZoneIsTouchedTouchesPerZoneTimesInASeededRandomOrder) {
  TouchStudyParams params = SmallParams();
  params.touches_per_zone = 3;
  params.condition_1_zone = false;
  params.condition_2_zones = false;
  params.condition_4_zones = false;  // only 6 zones: 18 touches per participant
  params.n_participants = 2;
  params.hold_s = 0.05F;
  const TouchStudyScenario scenario(params, MugParams{}, HandParams{});
  ASSERT_EQ(scenario.scenes().size(), 2U);
  std::vector<std::vector<int>> orders;
  for (std::size_t scene = 0; scene < 2; ++scene) {
    const TouchTruth truth = scenario.Truth(scene);
    std::map<int, int> counts;
    std::vector<int> order;
    for (const TouchTrial& trial : truth.trials) {
      ++counts[trial.zone_id];
      order.push_back(trial.zone_id);
    }
    ASSERT_EQ(counts.size(), 6U);
    for (const auto& [zone, count] : counts) EXPECT_EQ(count, 3) << "zone " << zone;
    EXPECT_FALSE(std::is_sorted(order.begin(), order.end()));
    // Every touching frame lies in its trial's touch range, which lasts hold_s.
    for (const TouchTrial& trial : truth.trials) {
      EXPECT_EQ(trial.touch_end_im_id - trial.touch_start_im_id, 2);  // round(0.05 s × 30 Hz)
      for (std::int64_t i = trial.start_im_id; i < trial.end_im_id; ++i) {
        const TouchTruthFrame& f = truth.frames[static_cast<std::size_t>(i)];
        EXPECT_EQ(f.trial_index, trial.trial_index);
        EXPECT_EQ(f.instructed_zone_id, trial.zone_id);
        EXPECT_EQ(f.touching, i >= trial.touch_start_im_id && i < trial.touch_end_im_id);
      }
    }
    orders.push_back(order);
  }
  EXPECT_NE(orders[0], orders[1]) << "two participants touched the zones in the same order";
  // Another seed, another order.
  params.seed += 1;
  const TouchStudyScenario other(params, MugParams{}, HandParams{});
  std::vector<int> other_order;
  for (const TouchTrial& trial : other.Truth(0).trials) other_order.push_back(trial.zone_id);
  EXPECT_NE(other_order, orders[0]);
}

TEST(TouchStudyTest, ConditionsFollowABalancedLatinSquare) {
  TouchStudyParams params = SmallParams();
  params.n_participants = 4;
  params.hold_s = 0.05F;
  const TouchStudyScenario scenario(params, MugParams{}, HandParams{});
  ASSERT_EQ(scenario.scenes().size(), 16U);
  const std::vector<std::vector<int>> expected = {{1, 2, 6, 4}, {2, 4, 1, 6}, {4, 6, 2, 1}, {6, 1, 4, 2}};
  for (std::size_t p = 0; p < 4; ++p) {
    EXPECT_EQ(scenario.participants()[p].condition_order, expected[p]) << "participant " << p + 1;
    for (std::size_t k = 0; k < 4; ++k) {
      const std::size_t scene = 4 * p + k;
      EXPECT_EQ(scenario.scenes()[scene].scene_id, static_cast<int>(scene) + 1);
      EXPECT_EQ(scenario.participant_of(scene).participant, static_cast<int>(p) + 1);
      EXPECT_EQ(scenario.n_zones_of(scene), expected[p][k]);
    }
  }
  EXPECT_EQ(scenario.scenes()[5].description,
            "touch study: participant 2 of 4 (camera's left), 4 zones (condition 2 of 4), 4 touches");
}

TEST(TouchStudyTest, SameSeedSameScenarioOtherSeedOtherScenario) {
  TouchStudyParams params = SmallParams();
  params.condition_4_zones = false;
  params.condition_6_zones = false;
  params.mug_move_probability = 1.0F;
  const TouchStudyScenario a(params, MugParams{}, HandParams{});
  const TouchStudyScenario b(params, MugParams{}, HandParams{});
  params.seed += 1;
  const TouchStudyScenario c(params, MugParams{}, HandParams{});
  ASSERT_EQ(a.scenes().size(), b.scenes().size());
  ScenarioFrame fa;
  ScenarioFrame fb;
  for (std::size_t scene = 0; scene < a.scenes().size(); ++scene) {
    ASSERT_EQ(a.scenes()[scene].n_frames, b.scenes()[scene].n_frames);
    // Backwards in b: frames do not depend on the order of calls.
    for (int i = a.scenes()[scene].n_frames - 1; i >= 0; --i) {
      a.Frame(scene, i, fa);
      b.Frame(scene, a.scenes()[scene].n_frames - 1 - i, fb);
      b.Frame(scene, i, fb);
      for (std::size_t k = 0; k < 2; ++k) {
        ASSERT_TRUE(fa.objects[k].camera_T_model.isApprox(fb.objects[k].camera_T_model, 0.0F));
      }
    }
  }
  EXPECT_NE(a.participants()[0].finger_radius_m, c.participants()[0].finger_radius_m);
  EXPECT_NE(a.Truth(0).trials[0].contact_model_m, c.Truth(0).trials[0].contact_model_m);
}

TEST(TouchStudyTest, MugMovesOnlyALittleAndOnlyBetweenTouches) {
  TouchStudyParams params = SmallParams();
  params.n_participants = 1;
  params.touches_per_zone = 2;
  params.hold_s = 0.05F;
  params.mug_move_probability = 1.0F;
  const TouchStudyScenario scenario(params, MugParams{}, HandParams{});
  ScenarioFrame frame;
  float largest_shift_m = 0.0F;
  for (std::size_t scene = 0; scene < scenario.scenes().size(); ++scene) {
    scenario.Frame(scene, 0, frame);
    const Pose first = frame.objects[0].camera_T_model;
    const Eigen::Vector3f axis_camera = first.linear().col(2);
    const TouchTruth truth = scenario.Truth(scene);
    for (int i = 0; i < scenario.scenes()[scene].n_frames; ++i) {
      scenario.Frame(scene, i, frame);
      const Pose& pose = frame.objects[0].camera_T_model;
      const float shift_m = (pose.translation() - first.translation()).norm();
      largest_shift_m = std::max(largest_shift_m, shift_m);
      EXPECT_LE(shift_m, params.mug_shift_m + 1e-5F);
      EXPECT_LE(RotationAngleBetweenRad(pose, first), params.mug_turn_deg * kPi / 180.0F + 1e-4F);
      EXPECT_GT(pose.linear().col(2).dot(axis_camera), 1.0F - 1e-5F) << "the mug tilted off the table";
      // Still while a trial is under way.
      const TouchTruthFrame& f = truth.frames[static_cast<std::size_t>(i)];
      if (f.trial_index >= 0) {
        const TouchTrial& trial = truth.trials[static_cast<std::size_t>(f.trial_index)];
        ScenarioFrame at_start;
        scenario.Frame(scene, static_cast<int>(trial.start_im_id), at_start);
        EXPECT_TRUE(pose.isApprox(at_start.objects[0].camera_T_model, 1e-6F));
      }
    }
  }
  EXPECT_GT(largest_shift_m, 0.5F * params.mug_shift_m) << "the mug never moved";
}

// Renders frames and checks what the camera sees: each zone, the touching fingertip, and
// most of the mug despite the hand.
TEST(TouchStudyTest, CameraSeesEveryZoneAndTheTouchingFingertip) {
  TouchStudyParams params = SmallParams();
  params.n_participants = 1;
  params.condition_2_zones = false;
  params.condition_4_zones = false;
  const TouchStudyScenario scenario(params, MugParams{}, HandParams{});
  const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  RenderedView view;
  RenderedView without_hand;
  ScenarioFrame frame;
  for (std::size_t scene = 0; scene < scenario.scenes().size(); ++scene) {
    const ZoneSet& zones = scenario.zones_of(scene);
    // At rest: every zone has pixels.
    scenario.Frame(scene, 0, frame);
    Render(intrinsics, frame.objects, frame.planes, RenderParams{}, view);
    const Pose model_T_camera = frame.objects[0].camera_T_model.inverse(Eigen::Isometry);
    std::map<int, int> pixels_per_zone;
    for (int y = 0; y < view.height_px; ++y) {
      for (int x = 0; x < view.width_px; ++x) {
        const std::size_t k = view.Index(x, y);
        if (view.labels[k] != 1) continue;
        const Eigen::Vector3f p_model =
            model_T_camera * intrinsics.Unproject(static_cast<float>(x), static_cast<float>(y), view.depth_m[k]);
        ++pixels_per_zone[zones.ZoneIdAt(p_model)];
      }
    }
    for (const Zone& zone : zones.zones()) {
      EXPECT_GE(pixels_per_zone[zone.id], 60) << scenario.n_zones_of(scene) << " zones, zone " << zone.id;
    }
    // Touching: the fingertip shows, and the hand leaves most of the mug in view.
    const TouchTruth truth = scenario.Truth(scene);
    for (const TouchTrial& trial : truth.trials) {
      const int i = static_cast<int>(trial.touch_start_im_id);
      scenario.Frame(scene, i, frame);
      Render(intrinsics, frame.objects, frame.planes, RenderParams{}, view);
      Render(intrinsics, {frame.objects[0]}, frame.planes, RenderParams{}, without_hand);
      const Eigen::Vector3f tip_camera = truth.frames[static_cast<std::size_t>(i)].fingertip_centre_camera_m;
      int fingertip_pixels = 0;
      int mug_pixels = 0;
      int mug_pixels_without_hand = 0;
      for (int y = 0; y < view.height_px; ++y) {
        for (int x = 0; x < view.width_px; ++x) {
          const std::size_t k = view.Index(x, y);
          mug_pixels += view.labels[k] == 1 ? 1 : 0;
          mug_pixels_without_hand += without_hand.labels[k] == 1 ? 1 : 0;
          if (view.labels[k] != kHandLabel) continue;
          const Eigen::Vector3f p = intrinsics.Unproject(static_cast<float>(x), static_cast<float>(y), view.depth_m[k]);
          if ((p - tip_camera).norm() < truth.finger_radius_m + 0.002F) ++fingertip_pixels;
        }
      }
      EXPECT_GE(fingertip_pixels, 10) << "zone " << trial.zone_id;
      EXPECT_GE(mug_pixels, params.min_mug_visible_share * 0.9F * static_cast<float>(mug_pixels_without_hand))
          << "zone " << trial.zone_id;
    }
  }
}

TEST(TouchStudyTest, WriteScenarioWritesTouchGroundTruthPerScene) {
  TouchStudyParams params = SmallParams();
  params.n_participants = 1;
  params.condition_2_zones = false;
  params.condition_4_zones = false;
  params.condition_6_zones = false;
  params.rate_hz = 5.0F;  // few frames to render
  const TouchStudyScenario scenario(params, MugParams{}, HandParams{});
  const std::filesystem::path folder = testing::ScratchDir("touch_study_write");
  ScenarioWriteOptions options;
  options.sensor = KinectSensorParams::Ideal();
  const ScenarioWriteResult result = WriteScenario(scenario, folder / "dataset", options);
  ASSERT_EQ(result.n_scenes, 1U);
  const TouchTruth read = ReadTouchTruth(folder / "dataset" / "test" / "000001" / "touch_gt.json");
  const TouchTruth expected = scenario.Truth(0);
  EXPECT_EQ(read.participant, 1);
  EXPECT_EQ(read.n_zones, 1);
  EXPECT_EQ(read.finger_radius_m, expected.finger_radius_m);
  ASSERT_EQ(read.frames.size(), static_cast<std::size_t>(scenario.scenes()[0].n_frames));
  ASSERT_EQ(read.trials.size(), 1U);
  EXPECT_EQ(read.trials[0].contact_model_m, expected.trials[0].contact_model_m);
  for (std::size_t i = 0; i < read.frames.size(); ++i) {
    EXPECT_EQ(read.frames[i].touching, expected.frames[i].touching);
    EXPECT_EQ(read.frames[i].fingertip_centre_camera_m, expected.frames[i].fingertip_centre_camera_m);
  }
}

TEST(TouchStudyTest, DefaultsAreInRangeAndSixteenParticipantsReachEveryZone) {
  TouchStudyParams params;
  for (const ParamInfo& info : DescribeParams(params)) {
    EXPECT_NO_THROW(SetParam(params, info.name, info.default_value, "test")) << info.name;
  }
  params.touches_per_zone = 2;  // the thesis' 16 participants, 26 touches each
  params.hold_s = 0.05F;
  const TouchStudyScenario scenario(params, MugParams{}, HandParams{});
  ASSERT_EQ(scenario.scenes().size(), 64U);
  for (const TouchStudyParticipant& who : scenario.participants()) {
    EXPECT_GE(who.finger_radius_m, params.finger_radius_min_m);
    EXPECT_LE(who.finger_radius_m, params.finger_radius_max_m);
    EXPECT_GE(who.hover_height_m, params.hover_height_min_m);
    EXPECT_LE(who.hover_height_m, params.hover_height_max_m);
    EXPECT_TRUE(who.on_left);
  }
}

TEST(TouchStudyTest, BadParametersAreErrors) {
  TouchStudyParams params = SmallParams();
  params.finger_radius_min_m = 0.012F;
  EXPECT_EQ(ErrorMessage([&] { (void)MakeTouchStudyScenario(params, MugParams{}, HandParams{}); }),
            "sim.touch_study: finger_radius_min_m 0.012 is more than finger_radius_max_m 0.01; expected min ≤ max");
  params = SmallParams();
  params.handle_side_deg = 60.0F;
  EXPECT_EQ(ErrorMessage([&] { (void)MakeTouchStudyScenario(params, MugParams{}, HandParams{}); }),
            "sim.touch_study: handle_side_deg 60 puts the handle inside the zones, which span ±71.6197° of the "
            "camera-facing side; expected |handle_side_deg| > 80.2467");
  params = SmallParams();
  params.condition_1_zone = params.condition_2_zones = params.condition_4_zones = params.condition_6_zones = false;
  EXPECT_EQ(ErrorMessage([&] { (void)MakeTouchStudyScenario(params, MugParams{}, HandParams{}); }),
            "sim.touch_study: every condition is off; expected at least one of condition_1_zone, condition_2_zones, "
            "condition_4_zones, condition_6_zones");
  params = SmallParams();
  params.min_mug_visible_share = 1.0F;  // no touch of the facing side leaves all of it in view
  const std::string message = ErrorMessage([&] { (void)MakeTouchStudyScenario(params, MugParams{}, HandParams{}); });
  EXPECT_EQ(message.rfind("sim.touch_study: participant 1, zone 1: no approach in 60 draws keeps the hand", 0), 0U)
      << message;
}

}  // namespace
}  // namespace touchtrack
