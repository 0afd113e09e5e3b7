// The wrist depth sensor's object estimate (issue 8, DESIGN §4/§5): the surface point of the
// object near the optical axis, measured per frame with robust statistics, then held in the
// world frame as the orbit pivot with hysteresis, re-centring and an "object lost" timeout.
//
// Real-time path: no heap, no exceptions, no OS calls, every loop bounded by kMaxDepthRays.
// The caller (firmware) converts the sensor's reading into DepthRay views (control/ knows
// nothing of hal/) and gives the sensor pose T_w_e and the reading's stamp.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace orbit::control {

// Same capacity as hal::kMaxRangeRays (control/ cannot include hal/); rays beyond it are ignored.
inline constexpr int kMaxDepthRays = 768;

// One ray of a depth frame, in the sensor frame {e} (x = optical axis).
struct DepthRay {
  Eigen::Vector3d d_e = Eigen::Vector3d::UnitX();  // direction (normalised by the estimator)
  double range = 0.0;                              // m along d_e, meaningful only when valid
  bool valid = false;
};

struct ObjectEstimatorConfig {
  // Region of interest: rays within this angle of the optical axis.
  double roi_half_angle = 0.14;  // rad (8 deg)
  // Ranges outside [min_range, max_range] or non-finite count as holes.
  double min_range = 0.05;  // m
  double max_range = 5.0;   // m
  // Inlier band around the ROI's median range: k * 1.4826 * MAD (a Gaussian sigma estimate),
  // clamped into [min_band, max_band]. The floor keeps a noise-free face (MAD = 0) from rejecting
  // the rays of a tilted face; the ceiling keeps a background wall out even when MAD is large.
  double mad_k = 3.0;
  double min_band = 0.01;  // m
  double max_band = 0.15;  // m
  // Confidence: enough inliers among all ROI rays (holes count against it) and a small spread.
  double min_inlier_fraction = 0.4;
  int min_inliers = 3;
  double max_spread = 0.015;  // m, RMS residual of the inliers' plane fit
  // Temporal filter: confident estimates within jump_threshold of the pivot are low-pass
  // filtered with gain filter_gain; farther ones move the pivot only after jump_frames
  // consecutive confident frames agreeing (within jump_threshold) with each other.
  double jump_threshold = 0.03;  // m
  int jump_frames = 3;
  double filter_gain = 0.3;  // (0, 1]: 1 = no filtering
  // No confident estimate for this long (stamp difference) -> lost.
  std::int64_t lost_timeout_ns = 500'000'000;
  // The pivot lies this far behind the seen surface point, along the line of sight (DESIGN §4:
  // the sensor sees the surface, the orbit turns about the object's inside; 0 = the surface).
  double depth_offset = 0.0;  // m

  // Empty when valid; otherwise "key: what is wrong" (a static string, init time only).
  std::string_view validate() const noexcept;
};

// One frame's measurement.
struct DepthMeasurement {
  bool confident = false;
  Eigen::Vector3d p_e = Eigen::Vector3d::Zero();  // surface point in {e}; set when inliers > 0
  double median_range = 0.0;                      // m, of the ROI's valid rays
  double band = 0.0;                              // m, inlier half-width used
  int roi_rays = 0;                               // rays in the ROI, holes included
  int valid_rays = 0;                             // of those, with a usable range
  int inliers = 0;
  double inlier_fraction = 0.0;  // inliers / roi_rays
  double spread = 0.0;           // m, RMS distance of the inlier points from their plane
  bool on_axis = false;          // p_e from the axis-plane intersection (else median along u)
};

// Scratch memory of the per-frame statistics (DESIGN §3 model/workspace split).
struct DepthWorkspace {
  std::array<double, kMaxDepthRays> a{};
  std::array<double, kMaxDepthRays> b{};
  std::array<int, kMaxDepthRays> index{};
};

// The per-frame robust estimate. Inliers: the ROI's usable rays within the band of the median
// range (median and MAD resist flicker, holes and a background behind the object). The point:
// the optical axis intersected with the least-squares plane of the inlier points, when that plane
// is well defined (on_axis = true) -- the surface point on the axis, also for a tilted face or an
// object partly outside the ROI; otherwise m * u, u the inliers' mean direction and m the median
// of their depths along u, r_i (d_i . u) (not the raw range: that removes the 1/cos bias of
// slanted rays). spread = the plane fit's RMS residual.
DepthMeasurement measure_surface_point(const ObjectEstimatorConfig& config,
                                       std::span<const DepthRay> rays, DepthWorkspace& ws) noexcept;

// What the estimator holds after an update.
struct ObjectEstimate {
  bool has_pivot = false;  // false until the first confident estimate
  bool lost = true;        // true until the first confident estimate, and after the timeout
  Eigen::Vector3d p_o_w = Eigen::Vector3d::Zero();  // pivot (surface point), world
  int pending_frames = 0;          // consecutive far estimates seen (hysteresis counter)
  bool recentred = false;          // this update carried out a re-centre request
  DepthMeasurement measurement{};  // this frame's
};

class ObjectEstimator {
 public:
  // The config must have passed validate() (init time); an invalid one gives defined but
  // meaningless results.
  explicit ObjectEstimator(const ObjectEstimatorConfig& config = {}) noexcept : config_(config) {}

  // One frame: rays in {e}, the sensor pose in the world, the reading's stamp.
  const ObjectEstimate& update(std::span<const DepthRay> rays, const Eigen::Isometry3d& T_w_e,
                               std::int64_t stamp_ns) noexcept;
  // The same with the frame already measured (measure_surface_point ran where the frame was:
  // in orbit-depthd, or in the simulator's stand-in).
  const ObjectEstimate& update(const DepthMeasurement& measurement, const Eigen::Isometry3d& T_w_e,
                               std::int64_t stamp_ns) noexcept;
  // The operator's re-centre: the next confident estimate becomes the pivot at once.
  void request_recentre() noexcept { recentre_ = true; }
  void cancel_recentre() noexcept { recentre_ = false; }
  void reset() noexcept;

  const ObjectEstimate& estimate() const noexcept { return state_; }
  const ObjectEstimatorConfig& config() const noexcept { return config_; }

 private:
  ObjectEstimatorConfig config_;
  DepthWorkspace ws_{};
  ObjectEstimate state_{};
  Eigen::Vector3d candidate_w_ = Eigen::Vector3d::Zero();
  bool recentre_ = false;
  bool has_confident_ = false;
  std::int64_t last_confident_ns_ = 0;
};

}  // namespace orbit::control
