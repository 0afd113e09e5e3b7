// Robust per-frame surface point and the hysteresis filter of the orbit pivot (issue 8).
#include "orbit/control/object_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <Eigen/Eigenvalues>

namespace orbit::control {
namespace {

// Median of v[0..n) (n > 0); reorders v. Even n: mean of the two middle values.
double median_in_place(double* v, int n) noexcept {
  const int mid = n / 2;
  std::nth_element(v, v + mid, v + n);
  const double upper = v[mid];
  if (n % 2 == 1) {
    return upper;
  }
  // After nth_element everything before mid is <= upper: the lower middle is their maximum.
  const double lower = *std::max_element(v, v + mid);
  return 0.5 * (lower + upper);
}

bool finite(const Eigen::Isometry3d& T) noexcept {
  return T.matrix().allFinite();
}

}  // namespace

std::string_view ObjectEstimatorConfig::validate() const noexcept {
  // Negated comparisons so that NaN fails them too.
  if (!(roi_half_angle > 0.0 && roi_half_angle < 1.5)) {
    return "roi_half_angle: must be in (0, 1.5) rad";
  }
  if (!(min_range >= 0.0 && max_range > min_range && std::isfinite(max_range))) {
    return "min_range/max_range: need 0 <= min_range < max_range < inf";
  }
  if (!(mad_k > 0.0 && std::isfinite(mad_k))) {
    return "mad_k: must be > 0";
  }
  if (!(min_band > 0.0 && max_band >= min_band && std::isfinite(max_band))) {
    return "min_band/max_band: need 0 < min_band <= max_band < inf";
  }
  if (!(min_inlier_fraction > 0.0 && min_inlier_fraction <= 1.0)) {
    return "min_inlier_fraction: must be in (0, 1]";
  }
  if (!(min_inliers >= 1 && min_inliers <= kMaxDepthRays)) {
    return "min_inliers: must be in [1, kMaxDepthRays]";
  }
  if (!(max_spread > 0.0 && std::isfinite(max_spread))) {
    return "max_spread: must be > 0";
  }
  if (!(jump_threshold > 0.0 && std::isfinite(jump_threshold))) {
    return "jump_threshold: must be > 0";
  }
  if (!(jump_frames >= 1)) {
    return "jump_frames: must be >= 1";
  }
  if (!(filter_gain > 0.0 && filter_gain <= 1.0)) {
    return "filter_gain: must be in (0, 1]";
  }
  if (!(lost_timeout_ns > 0)) {
    return "lost_timeout_ns: must be > 0";
  }
  if (!(depth_offset >= 0.0 && depth_offset <= 1.0)) {
    return "depth_offset: must be in [0, 1] m";
  }
  return {};
}

DepthMeasurement measure_surface_point(const ObjectEstimatorConfig& config,
                                       std::span<const DepthRay> rays,
                                       DepthWorkspace& ws) noexcept {
  DepthMeasurement m;
  const int n = static_cast<int>(std::min<std::size_t>(rays.size(), kMaxDepthRays));
  const double cos_roi = std::cos(config.roi_half_angle);

  // 1. ROI and holes. ws.index keeps the usable rays, ws.a their ranges.
  int valid = 0;
  for (int i = 0; i < n; ++i) {
    const DepthRay& ray = rays[static_cast<std::size_t>(i)];
    const double norm = ray.d_e.norm();
    if (!(norm > 1e-9) || !std::isfinite(norm)) {
      continue;  // no direction: not a ray of the ROI either
    }
    if (ray.d_e.x() / norm < cos_roi) {
      continue;
    }
    ++m.roi_rays;
    if (!ray.valid || !std::isfinite(ray.range) || ray.range < config.min_range ||
        ray.range > config.max_range) {
      continue;
    }
    ws.index[static_cast<std::size_t>(valid)] = i;
    ws.a[static_cast<std::size_t>(valid)] = ray.range;
    ++valid;
  }
  m.valid_rays = valid;
  if (valid == 0) {
    return m;
  }

  // 2. Median and MAD of the valid ranges (ws.b is the scratch copy the selection reorders).
  std::copy_n(ws.a.begin(), valid, ws.b.begin());
  const double med = median_in_place(ws.b.data(), valid);
  for (int k = 0; k < valid; ++k) {
    ws.b[static_cast<std::size_t>(k)] = std::abs(ws.a[static_cast<std::size_t>(k)] - med);
  }
  const double mad = median_in_place(ws.b.data(), valid);
  m.median_range = med;
  m.band = std::clamp(config.mad_k * 1.4826 * mad, config.min_band, config.max_band);

  // 3. Inliers (compacted into ws.index) and their mean direction.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int inliers = 0;
  for (int k = 0; k < valid; ++k) {
    if (std::abs(ws.a[static_cast<std::size_t>(k)] - med) <= m.band) {
      const int i = ws.index[static_cast<std::size_t>(k)];
      ws.index[static_cast<std::size_t>(inliers)] = i;
      ++inliers;
      sum += rays[static_cast<std::size_t>(i)].d_e.normalized();
    }
  }
  m.inliers = inliers;
  m.inlier_fraction = static_cast<double>(inliers) / static_cast<double>(m.roi_rays);
  if (inliers == 0) {
    return m;  // cannot happen (the median's ray is within any band >= 0), kept for safety
  }
  const Eigen::Vector3d u = sum.normalized();

  // 4. Depths along u (their median is the fallback point) and the inliers' 3-D moments.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int k = 0; k < inliers; ++k) {
    const DepthRay& ray = rays[static_cast<std::size_t>(ws.index[static_cast<std::size_t>(k)])];
    const Eigen::Vector3d d = ray.d_e.normalized();
    ws.a[static_cast<std::size_t>(k)] = ray.range * d.dot(u);
    centroid += ray.range * d;
  }
  centroid /= inliers;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double x_min = centroid.x();
  double x_max = centroid.x();
  for (int k = 0; k < inliers; ++k) {
    const DepthRay& ray = rays[static_cast<std::size_t>(ws.index[static_cast<std::size_t>(k)])];
    const Eigen::Vector3d p = ray.range * ray.d_e.normalized();
    const Eigen::Vector3d e = p - centroid;
    cov += e * e.transpose();
    x_min = std::min(x_min, p.x());
    x_max = std::max(x_max, p.x());
  }
  cov /= inliers;
  const double depth = median_in_place(ws.a.data(), inliers);
  m.p_e = depth * u;
  m.on_axis = false;

  // 5. The local surface: a least-squares plane through the inliers (normal = eigenvector of the
  // smallest eigenvalue). Its RMS residual is the spread (noise and roughness, independent of
  // how the face is tilted). Where the plane is well defined, the point is the optical axis's
  // intersection with it: the surface point on the axis, even when the inliers are off-centre
  // in the ROI (an object partly outside it), which the median along u is not.
  if (inliers >= 3) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d lambda = eig.eigenvalues().cwiseMax(0.0);  // ascending
    m.spread = std::sqrt(lambda(0));
    const Eigen::Vector3d n = eig.eigenvectors().col(0);
    // Well defined: the points span two directions (not a line of rays) and the axis is not
    // grazing the plane (beyond 75 deg its intersection amplifies noise).
    const bool spans_plane = lambda(1) > 4.0 * lambda(0) && lambda(1) > 1e-10;
    if (spans_plane && std::abs(n.x()) >= 0.26) {
      const double t = n.dot(centroid) / n.x();
      if (t >= x_min - m.band && t <= x_max + m.band && t > 0.0) {
        m.p_e = Eigen::Vector3d(t, 0.0, 0.0);
        m.on_axis = true;
      }
    }
  }
  m.confident = inliers >= config.min_inliers && m.inlier_fraction >= config.min_inlier_fraction &&
                m.spread <= config.max_spread;
  return m;
}

void ObjectEstimator::reset() noexcept {
  state_ = ObjectEstimate{};
  candidate_w_.setZero();
  recentre_ = false;
  has_confident_ = false;
  last_confident_ns_ = 0;
}

const ObjectEstimate& ObjectEstimator::update(std::span<const DepthRay> rays,
                                              const Eigen::Isometry3d& T_w_e,
                                              std::int64_t stamp_ns) noexcept {
  return update(measure_surface_point(config_, rays, ws_), T_w_e, stamp_ns);
}

const ObjectEstimate& ObjectEstimator::update(const DepthMeasurement& measurement,
                                              const Eigen::Isometry3d& T_w_e,
                                              std::int64_t stamp_ns) noexcept {
  state_.measurement = measurement;
  state_.recentred = false;
  // Without a usable pose the measurement cannot be placed in the world: treat it as none.
  const double seen = state_.measurement.p_e.norm();
  const bool confident = state_.measurement.confident && finite(T_w_e) &&
                         state_.measurement.p_e.allFinite() && seen > 0.0;

  if (!confident) {
    // Hysteresis needs consecutive agreeing frames: a gap restarts the count.
    state_.pending_frames = 0;
    if (has_confident_ && stamp_ns - last_confident_ns_ >= config_.lost_timeout_ns) {
      state_.lost = true;
    }
    return state_;
  }

  const Eigen::Vector3d p_e = state_.measurement.p_e * ((seen + config_.depth_offset) / seen);
  const Eigen::Vector3d p_w = T_w_e * p_e;
  has_confident_ = true;
  last_confident_ns_ = stamp_ns;

  // First estimate, operator's re-centre, or recovery after "lost" (the object may have moved
  // meanwhile, so the old pivot means nothing): take the estimate at once.
  if (!state_.has_pivot || recentre_ || state_.lost) {
    state_.p_o_w = p_w;
    state_.has_pivot = true;
    state_.lost = false;
    state_.pending_frames = 0;
    state_.recentred = recentre_;
    recentre_ = false;
    return state_;
  }

  if ((p_w - state_.p_o_w).norm() <= config_.jump_threshold) {
    state_.p_o_w += config_.filter_gain * (p_w - state_.p_o_w);
    state_.pending_frames = 0;
    return state_;
  }

  // A far estimate: count it only if it agrees with the previous far one, so flicker between
  // different outliers never adds up to a jump.
  if (state_.pending_frames > 0 && (p_w - candidate_w_).norm() <= config_.jump_threshold) {
    ++state_.pending_frames;
  } else {
    state_.pending_frames = 1;
  }
  candidate_w_ = p_w;
  if (state_.pending_frames >= config_.jump_frames) {
    state_.p_o_w = p_w;
    state_.pending_frames = 0;
  }
  return state_;
}

}  // namespace orbit::control
