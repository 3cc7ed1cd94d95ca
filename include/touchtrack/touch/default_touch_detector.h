// Our touch detector (TouchKind::kDefault): see touch.h for the steps.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "touchtrack/touch/crop_render.h"
#include "touchtrack/touch/touch.h"

namespace touchtrack {

class DefaultTouchDetector final : public TouchDetector {
 public:
  // Throws Error for a parameter out of range, leave_gap_m < enter_gap_m or enter_max_gap_m < enter_gap_m.
  explicit DefaultTouchDetector(const TouchParams& params);

  [[nodiscard]] TouchResult Update(const TouchInput& input) override;
  void Reset() override;

 private:
  struct FingerPoint {
    int x = 0;
    int y = 0;
    Eigen::Vector3f p_camera = Eigen::Vector3f::Zero();
    float surface_distance_m = 0.0F;
    Eigen::Vector3f surface_camera = Eigen::Vector3f::Zero();  // nearest rendered surface point
  };
  // A connected region of occluder pixels that may be the finger: members_[begin, end).
  struct Candidate {
    std::size_t begin = 0;
    std::size_t end = 0;
    int n_over = 0;        // pixels in front of the rendered surface
    int size = 0;          // pixels in front of it or beside its silhouette
    int n_object_color = 0;  // of them, pixels of a model colour (hue and saturation)
    bool reaches = false;  // some of its points within search_radius_m of the surface (worked out when it matters)
    float held_distance_m = 0.0F;  // from the held touch's last fingertip to its nearest point (+inf: none held)
  };

  void RenderModel(const TouchInput& input, const CropRect& rect);
  void Classify(const TouchInput& input);
  [[nodiscard]] bool ExplainedBySilhouette(int x, int y, float z) const;
  bool SelectFinger();
  [[nodiscard]] float HeldFingertipDistanceM(const Candidate& candidate, const std::optional<Eigen::Vector3f>& held_camera) const;
  [[nodiscard]] bool InSearchBox(const Eigen::Vector3f& p_camera) const;
  [[nodiscard]] bool Reaches(const Candidate& candidate) const;
  // Nearest rendered surface point to p_camera, searched around its pixel (stride px apart).
  [[nodiscard]] float NearestSurface(const Eigen::Vector3f& p_camera, int stride, Eigen::Vector3f& nearest) const;
  [[nodiscard]] Eigen::Vector3f FitSphere(const std::vector<Eigen::Vector3f>& tip, const Eigen::Vector3f& tip_mean,
                                          float radius) const;
  [[nodiscard]] Eigen::Vector3f FitFingertip(const Eigen::Vector3f& tip_mean, float radius) const;
  [[nodiscard]] float FingerRadius() const;
  void MeasureRadius(const std::vector<Eigen::Vector3f>& tip, const Eigen::Vector3f& centre, float radius);
  [[nodiscard]] bool PlausibleRadius(float r) const;
  void CalibrateRadius();
  void MeasureFinger(TouchResult& result);
  [[nodiscard]] std::optional<Eigen::Vector3f> SettledContact() const;
  [[nodiscard]] bool DownConfirmed() const;
  void ApplyHysteresis(const TouchInput& input, TouchResult& result);

  TouchParams params_;
  // Per frame, reused.
  CropDepth model_depth_;
  std::vector<Eigen::Vector3f> vertices_camera_;
  std::vector<Eigen::Vector3f> surface_camera_;   // rendered surface points of the crop (zero where none)
  std::vector<Eigen::Vector3f> measured_camera_;  // measured points of the crop (z = 0 where none)
  std::vector<std::uint8_t> kind_;                // per crop pixel: see Classify
  std::vector<std::uint8_t> object_color_;        // per crop pixel: 1 where it has a model colour
  std::vector<int> component_;                    // per crop pixel: region index or -1
  std::vector<int> members_;                      // the regions' crop pixels, region after region
  std::vector<Candidate> candidates_;
  std::vector<FingerPoint> finger_;
  std::vector<Hsv> model_hues_;                   // saturated hues of the model's colours
  const Mesh* hues_of_ = nullptr;
  CameraIntrinsics intrinsics_;
  Pose model_T_camera_ = Pose::Identity();
  Eigen::Vector3f box_min_model_ = Eigen::Vector3f::Zero();
  Eigen::Vector3f box_max_model_ = Eigen::Vector3f::Zero();
  float model_z_min_m_ = 0.0F;
  float model_z_max_m_ = 0.0F;
  // Hysteresis state.
  bool touching_ = false;
  int up_count_ = 0;
  int missing_count_ = 0;
  std::optional<Eigen::Vector3f> smoothed_contact_model_m_;
  std::vector<Eigen::Vector3f> down_contacts_model_m_;  // raw contact points of the pending touch's frames (newest last)
  std::vector<float> down_gaps_m_;                      // the gaps of its frames, one per frame (newest last)
  std::vector<float> radius_history_;  // the finger's measured radii, this sequence
  std::optional<float> frame_implied_radius_m_;  // this frame's: the radius that makes its gap zero
  std::vector<float> touch_implied_radii_m_;     // the held touch's contact frames' implied radii
  std::vector<float> calibrated_radii_m_;        // the last held touches' calibrations (oldest first)
  std::optional<Eigen::Vector3f> held_fingertip_model_m_;  // the fingertip of the held or pending touch's last contact
};

}  // namespace touchtrack
