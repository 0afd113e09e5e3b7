#include "orbit/fw/obstacle_memory.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "orbit/control/footprint_distance.hpp"

namespace orbit::fw {

namespace {

bool usable_ray(const hal::RangeReading& scan, const hal::RangeRay& ray) noexcept {
  return ray.valid && std::isfinite(ray.range) && std::isfinite(ray.azimuth) &&
         std::isfinite(ray.elevation) && ray.range >= scan.min_range && ray.range <= scan.max_range;
}

// The ray's end point in base_link: through the laser's mount, azimuth about z then elevation
// (hal::RangeRay).
Eigen::Vector2d ray_point_in_base(const hal::RangeRay& ray,
                                  const Eigen::Isometry3d& base_to_laser) noexcept {
  const double ce = std::cos(ray.elevation);
  const Eigen::Vector3d p_s(ray.range * ce * std::cos(ray.azimuth),
                            ray.range * ce * std::sin(ray.azimuth),
                            ray.range * std::sin(ray.elevation));
  const Eigen::Vector3d p_b = base_to_laser * p_s;
  return {p_b.x(), p_b.y()};
}

// The smallest circle containing circles a and b.
control::CircleObstacle enclosing(const control::CircleObstacle& a,
                                  const control::CircleObstacle& b) noexcept {
  const Eigen::Vector2d ab = b.p_w - a.p_w;
  const double d = ab.norm();
  if (d + b.radius <= a.radius) {
    return a;
  }
  if (d + a.radius <= b.radius) {
    return b;
  }
  const double r = 0.5 * (d + a.radius + b.radius);
  // d > 0 here: with d = 0 one circle contains the other.
  return {a.p_w + ((r - a.radius) / d) * ab, r};
}

bool covers(const control::CircleObstacle& c, const Eigen::Vector2d& p) noexcept {
  return (p - c.p_w).squaredNorm() <= c.radius * c.radius;
}

double clamp_finite(double v, double lo, double hi) noexcept {
  return std::isfinite(v) ? std::clamp(v, lo, hi) : lo;
}

}  // namespace

std::string_view ObstacleMemoryConfig::validate() const noexcept {
  // Negated comparisons so that NaN fails them too.
  if (!(max_points >= 1 && max_points <= control::kMaxObstacles)) {
    return "max_points: must be in [1, 64] (control::kMaxObstacles)";
  }
  if (!(cluster_radius > 0.0 && cluster_radius <= 1.0)) {
    return "cluster_radius: must be in (0, 1] m";
  }
  if (!(max_radius >= 0.0 && max_radius <= 1.0)) {
    return "max_radius: must be in [0, 1] m";
  }
  if (!(memory_time >= 0.0 && memory_time <= 3600.0)) {
    return "memory_time: must be in [0, 3600] s";
  }
  if (!(clear_margin >= 0.0 && clear_margin <= 1.0)) {
    return "clear_margin: must be in [0, 1] m";
  }
  if (!(max_distance > 0.0 && max_distance <= 100.0)) {
    return "max_distance: must be in (0, 100] m";
  }
  return {};
}

ObstacleMemory::ObstacleMemory(const ObstacleMemoryConfig& config) noexcept : config_(config) {
  config_.max_points = std::clamp(config_.max_points, 1, control::kMaxObstacles);
  config_.cluster_radius = clamp_finite(config_.cluster_radius, 1e-6, 1.0);
  config_.max_radius = clamp_finite(config_.max_radius, 0.0, 1.0);
  config_.memory_time = clamp_finite(config_.memory_time, 0.0, 3600.0);
  config_.clear_margin = clamp_finite(config_.clear_margin, 0.0, 1.0);
  config_.max_distance = clamp_finite(config_.max_distance, 1e-6, 100.0);
}

double footprint_distance(const control::RobotModel& model, const control::BasePose& pose,
                          const control::CircleObstacle& ob) noexcept {
  const Eigen::Vector2d p_b =
      Eigen::Rotation2Dd(-pose.theta) * (ob.p_w - Eigen::Vector2d(pose.x, pose.y));
  return control::rectangle_signed_distance(0.5 * model.footprint.length,
                                            0.5 * model.footprint.width, p_b)
             .distance -
         ob.radius;
}

double ObstacleMemory::distance(const control::BasePose& pose,
                                const control::CircleObstacle& ob) const noexcept {
  const Eigen::Vector2d p_b =
      Eigen::Rotation2Dd(-pose.theta) * (ob.p_w - Eigen::Vector2d(pose.x, pose.y));
  return control::rectangle_signed_distance(hx_, hy_, p_b).distance - ob.radius;
}

void ObstacleMemory::integrate(const hal::RangeReading& scan, const control::RobotModel& model,
                               const control::BasePose& base_at_scan) noexcept {
  ++counters_.scans;
  if (!std::isfinite(base_at_scan.x) || !std::isfinite(base_at_scan.y) ||
      !std::isfinite(base_at_scan.theta)) {
    return;  // no pose, no world points (the cycle faults on an invalid pose anyway)
  }
  hx_ = 0.5 * model.footprint.length;
  hy_ = 0.5 * model.footprint.width;
  // Clearing first, so that a remembered obstacle the scan looks through cannot take its points.
  clear_by_free_space(scan, model, base_at_scan);
  expire(scan.stamp_ns);
  const int n_clusters = make_clusters(scan, model, base_at_scan);
  merge_clusters(n_clusters);
  keep_nearest(n_clusters, base_at_scan, scan.stamp_ns);
}

int ObstacleMemory::make_clusters(const hal::RangeReading& scan, const control::RobotModel& model,
                                  const control::BasePose& pose) noexcept {
  const int n = std::clamp(scan.count, 0, hal::kMaxRangeRays);
  // The mean angular step, for the gap a cluster's samples leave on the surface.
  double step = 0.0;
  if (config_.widen_by_ray_gap && n >= 2) {
    const double a0 = scan.rays[0].azimuth;
    const double a1 = scan.rays[static_cast<std::size_t>(n - 1)].azimuth;
    if (std::isfinite(a0) && std::isfinite(a1)) {
      step = std::abs(a1 - a0) / (n - 1);
    }
  }
  const Eigen::Rotation2Dd R_w_b(pose.theta);
  const Eigen::Vector2d t_w_b(pose.x, pose.y);
  const Eigen::Rotation2Dd R_b_w(-pose.theta);

  int count = 0;
  bool open = false;
  Eigen::Vector2d prev = Eigen::Vector2d::Zero();  // the previous point of the open cluster
  Eigen::Vector2d c = Eigen::Vector2d::Zero();     // its covering circle
  double r = 0.0;
  double far_range = 0.0;  // the farthest ray of the cluster: the largest gap between samples
  int last_inside = -1;    // the remembered obstacle the previous point fell in

  const auto close = [&]() noexcept {
    Cluster& k = clusters_[static_cast<std::size_t>(count++)];
    k.ob = {c, r + 0.5 * far_range * step};
    k.distance =
        control::rectangle_signed_distance(hx_, hy_, R_b_w * (c - t_w_b)).distance - k.ob.radius;
    k.merged = false;
    k.stamp_ns = scan.stamp_ns;
    open = false;
  };

  for (int i = 0; i < n; ++i) {
    const hal::RangeRay& ray = scan.rays[static_cast<std::size_t>(i)];
    if (!usable_ray(scan, ray)) {
      ++counters_.rays_ignored;
      continue;
    }
    const Eigen::Vector2d p_b = ray_point_in_base(ray, model.base_to_laser);
    if (control::rectangle_signed_distance(hx_, hy_, p_b).distance > config_.max_distance) {
      continue;
    }
    ++counters_.points_in;
    const Eigen::Vector2d p = t_w_b + R_w_b * p_b;
    // A point inside a remembered obstacle confirms it (it is still there) and needs nothing new:
    // so the memory grows only by surface it does not cover yet, not by every re-sampling of
    // the same surface. Consecutive points mostly fall in the same one: try that first.
    int inside = -1;
    if (last_inside >= 0 && covers(entries_[static_cast<std::size_t>(last_inside)].ob, p)) {
      inside = last_inside;
    } else {
      for (int j = 0; j < count_ && inside < 0; ++j) {
        if (covers(entries_[static_cast<std::size_t>(j)].ob, p)) {
          inside = j;
        }
      }
    }
    if (inside >= 0) {
      entries_[static_cast<std::size_t>(inside)].last_seen_ns = scan.stamp_ns;
      ++counters_.points_confirmed;
      last_inside = inside;
      if (open) {
        close();
      }
      continue;
    }
    if (open && (p - prev).norm() <= config_.cluster_radius) {
      // Grow the covering circle just enough to take p in (the old circle stays inside the new
      // one, so every earlier point stays covered), if it stays within max_radius.
      const double d = (p - c).norm();
      if (d <= r) {
        prev = p;
        far_range = std::max(far_range, ray.range);
        continue;
      }
      const double r_new = 0.5 * (r + d);
      if (r_new <= config_.max_radius) {
        c += ((r_new - r) / d) * (p - c);
        r = r_new;
        prev = p;
        far_range = std::max(far_range, ray.range);
        continue;
      }
    }
    if (open) {
      close();
    }
    open = true;
    prev = p;
    c = p;
    r = 0.0;
    far_range = ray.range;
  }
  if (open) {
    close();
  }
  counters_.clusters += static_cast<std::uint64_t>(count);
  return count;
}

void ObstacleMemory::clear_by_free_space(const hal::RangeReading& scan,
                                         const control::RobotModel& model,
                                         const control::BasePose& pose) noexcept {
  const int n = std::clamp(scan.count, 0, hal::kMaxRangeRays);
  if (n < 1 || count_ == 0) {
    return;
  }
  // Bearings are looked up by bisection: the azimuths must increase.
  for (int i = 0; i < n; ++i) {
    const double a = scan.rays[static_cast<std::size_t>(i)].azimuth;
    if (!std::isfinite(a) || (i > 0 && !(a > scan.rays[static_cast<std::size_t>(i - 1)].azimuth))) {
      ++counters_.unordered_scans;
      return;
    }
  }
  const double az_first = scan.rays[0].azimuth;
  const double az_last = scan.rays[static_cast<std::size_t>(n - 1)].azimuth;
  const double half_step = n >= 2 ? 0.5 * (az_last - az_first) / (n - 1) : 0.0;
  const Eigen::Isometry3d T_l_b = model.base_to_laser.inverse();
  const double z_laser_b = model.base_to_laser.translation().z();
  const Eigen::Rotation2Dd R_b_w(-pose.theta);
  const Eigen::Vector2d t_w_b(pose.x, pose.y);
  const auto first_at_or_after = [&](double a) noexcept {
    int lo = 0;
    int hi = n;  // answer in [lo, hi]
    while (lo < hi) {
      const int mid = lo + (hi - lo) / 2;
      if (scan.rays[static_cast<std::size_t>(mid)].azimuth < a) {
        lo = mid + 1;
      } else {
        hi = mid;
      }
    }
    return lo;
  };

  int kept = 0;
  for (int j = 0; j < count_; ++j) {
    const Entry& e = entries_[static_cast<std::size_t>(j)];
    const Eigen::Vector2d p_b = R_b_w * (e.ob.p_w - t_w_b);
    const Eigen::Vector3d p_l = T_l_b * Eigen::Vector3d(p_b.x(), p_b.y(), z_laser_b);
    const double rho = std::hypot(p_l.x(), p_l.y());
    const double r = e.ob.radius;
    bool cleared = false;
    if (rho > r && rho - r >= scan.min_range) {
      const double beta = std::atan2(p_l.y(), p_l.x());
      const double alpha = std::asin(r / rho);
      if (beta - alpha >= az_first - half_step && beta + alpha <= az_last + half_step) {
        // The rays across the circle; a circle narrower than the ray spacing: the nearest ray.
        int i_lo = first_at_or_after(beta - alpha);
        int i_hi = first_at_or_after(beta + alpha + 1e-12) - 1;
        if (i_lo > i_hi) {
          const int i = std::clamp(i_lo, 0, n - 1);
          const int k = std::clamp(i_lo - 1, 0, n - 1);
          const double da = std::abs(scan.rays[static_cast<std::size_t>(i)].azimuth - beta);
          const double db = std::abs(scan.rays[static_cast<std::size_t>(k)].azimuth - beta);
          i_lo = i_hi = (db < da) ? k : i;
        }
        // Cleared only if every ray across it returns from beyond it: a ray with no echo proves
        // nothing, and a nearer return may hide it.
        bool through = true;
        for (int i = i_lo; i <= i_hi && through; ++i) {
          const hal::RangeRay& ray = scan.rays[static_cast<std::size_t>(i)];
          through = usable_ray(scan, ray) &&
                    ray.range * std::cos(ray.elevation) > rho + r + config_.clear_margin;
        }
        cleared = through;
      }
    }
    if (cleared) {
      ++counters_.cleared_free_space;
      continue;
    }
    entries_[static_cast<std::size_t>(kept++)] = e;
  }
  count_ = kept;
}

void ObstacleMemory::expire(std::int64_t now_ns) noexcept {
  const double limit_ns = config_.memory_time * 1e9;
  int kept = 0;
  for (int j = 0; j < count_; ++j) {
    const Entry& e = entries_[static_cast<std::size_t>(j)];
    if (static_cast<double>(now_ns - e.last_seen_ns) > limit_ns) {
      ++counters_.expired;
      continue;
    }
    entries_[static_cast<std::size_t>(kept++)] = e;
  }
  count_ = kept;
}

void ObstacleMemory::merge_clusters(int n_clusters) noexcept {
  // A new cluster next to a remembered obstacle joins it when the circle covering both stays
  // small: surface seen afresh at the edge of what is remembered. Otherwise both are kept.
  const double link2 = config_.cluster_radius * config_.cluster_radius;
  for (int k = 0; k < n_clusters; ++k) {
    Cluster& cl = clusters_[static_cast<std::size_t>(k)];
    int best = -1;
    control::CircleObstacle best_union{};
    for (int j = 0; j < count_; ++j) {
      const Entry& e = entries_[static_cast<std::size_t>(j)];
      if ((e.ob.p_w - cl.ob.p_w).squaredNorm() > link2) {
        continue;
      }
      const control::CircleObstacle u = enclosing(e.ob, cl.ob);
      if (best < 0 || u.radius < best_union.radius) {
        best = j;
        best_union = u;
      }
    }
    if (best < 0) {
      continue;
    }
    Entry& e = entries_[static_cast<std::size_t>(best)];
    if (best_union.radius > std::max({config_.max_radius, e.ob.radius, cl.ob.radius})) {
      continue;
    }
    e.ob = best_union;  // covers both: conservative
    e.last_seen_ns = cl.stamp_ns;
    cl.merged = true;
    ++counters_.merged;
  }
}

void ObstacleMemory::keep_nearest(int n_clusters, const control::BasePose& pose,
                                  std::int64_t stamp_ns) noexcept {
  // Candidates: remembered obstacles (index j), then the scan's new clusters (index
  // count_ + k); the max_points nearest by insertion into a sorted list, ties in that order.
  const int cap = config_.max_points;
  std::array<int, control::kMaxObstacles> pick{};
  std::array<double, control::kMaxObstacles> pick_d{};
  int n_pick = 0;
  int candidates = 0;
  const auto offer = [&](int id, double d) noexcept {
    ++candidates;
    int pos = n_pick;
    while (pos > 0 && pick_d[static_cast<std::size_t>(pos - 1)] > d) {
      --pos;
    }
    if (pos >= cap) {
      return;
    }
    for (int q = std::min(n_pick, cap - 1); q > pos; --q) {
      pick[static_cast<std::size_t>(q)] = pick[static_cast<std::size_t>(q - 1)];
      pick_d[static_cast<std::size_t>(q)] = pick_d[static_cast<std::size_t>(q - 1)];
    }
    pick[static_cast<std::size_t>(pos)] = id;
    pick_d[static_cast<std::size_t>(pos)] = d;
    n_pick = std::min(n_pick + 1, cap);
  };
  for (int j = 0; j < count_; ++j) {
    const double d = distance(pose, entries_[static_cast<std::size_t>(j)].ob);
    if (!(d <= config_.max_distance)) {
      ++counters_.dropped_distance;
      continue;
    }
    offer(j, d);
  }
  for (int k = 0; k < n_clusters; ++k) {
    const Cluster& cl = clusters_[static_cast<std::size_t>(k)];
    if (!cl.merged) {
      offer(count_ + k, cl.distance);
    }
  }
  counters_.dropped_capacity += static_cast<std::uint64_t>(candidates - n_pick);

  // Rebuild in memory order (remembered first, then new), so that the result does not depend
  // on how distances tie.
  std::sort(pick.begin(), pick.begin() + n_pick);
  std::array<Entry, control::kMaxObstacles> next{};
  for (int q = 0; q < n_pick; ++q) {
    const int id = pick[static_cast<std::size_t>(q)];
    if (id < count_) {
      next[static_cast<std::size_t>(q)] = entries_[static_cast<std::size_t>(id)];
    } else {
      next[static_cast<std::size_t>(q)] = {clusters_[static_cast<std::size_t>(id - count_)].ob,
                                           stamp_ns};
    }
  }
  entries_ = next;
  count_ = n_pick;
}

int ObstacleMemory::nearest(std::span<control::CircleObstacle> out,
                            const control::BasePose& base_now) const noexcept {
  std::array<int, control::kMaxObstacles> order{};
  std::array<double, control::kMaxObstacles> order_d{};
  for (int j = 0; j < count_; ++j) {
    const double d = distance(base_now, entries_[static_cast<std::size_t>(j)].ob);
    int pos = j;
    while (pos > 0 && order_d[static_cast<std::size_t>(pos - 1)] > d) {
      order[static_cast<std::size_t>(pos)] = order[static_cast<std::size_t>(pos - 1)];
      order_d[static_cast<std::size_t>(pos)] = order_d[static_cast<std::size_t>(pos - 1)];
      --pos;
    }
    order[static_cast<std::size_t>(pos)] = j;
    order_d[static_cast<std::size_t>(pos)] = d;
  }
  const int n =
      std::min(count_, static_cast<int>(std::min<std::size_t>(out.size(), control::kMaxObstacles)));
  for (int q = 0; q < n; ++q) {
    out[static_cast<std::size_t>(q)] =
        entries_[static_cast<std::size_t>(order[static_cast<std::size_t>(q)])].ob;
  }
  return n;
}

}  // namespace orbit::fw
