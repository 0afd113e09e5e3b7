// A world-frame memory of the base laser's obstacles, so that what the base has turned its back
// on stays in the QP (the URG-04LX sees 240 degrees at the front only).
//
// A scan point inside a remembered obstacle refreshes it. The other points are cut into clusters
// of consecutive rays whose points lie close together; a cluster becomes a CircleObstacle whose
// circle covers every point of it. A covering circle is conservative for the controller's row at
// ANY base pose, not just the one of the scan: the footprint's signed distance is 1-Lipschitz, so
// sd(centre) - radius <= sd(p) for every covered p. (A cluster's single nearest point is only the
// nearest at the scan's pose; after the base turns, another point of the same cluster may be
// nearer.) Each circle is further widened by half the gap between rays at its range, the surface a
// scan cannot see between two samples.
//
// Remembered obstacles are deleted when the scanner looks through them (every ray across the
// circle reaches beyond it by clear_margin), refreshed when scan points fall inside them or a
// new cluster merges with them (if the circle covering both stays within max_radius), and
// expire memory_time after they were last seen (behind the base, occluded, or under rays with no
// return: a missing echo is no proof of free space). Over capacity the nearest to the footprint
// are kept. The memory is only as good as the base pose it is given (odometry drift moves it).
//
// Real-time: no heap, noexcept, loops bounded by hal::kMaxRangeRays and control::kMaxObstacles.
// The object holds its scratch space (about 40 KB): make it a member, not a stack variable.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include "orbit/control/robot_model.hpp"
#include "orbit/control/types.hpp"
#include "orbit/control/whole_body_controller.hpp"
#include "orbit/hal/range_sensor.hpp"

namespace orbit::fw {

struct ObstacleMemoryConfig {
  int max_points = 32;           // obstacles remembered, 1..control::kMaxObstacles
  double cluster_radius = 0.05;  // m: neighbouring points closer than this join one cluster, and
                                 // a new cluster this close to a remembered one merges with it
  double max_radius = 0.02;      // m: largest covering radius of one obstacle (bounds how much
                                 // larger than the real thing a remembered obstacle looks)
  double memory_time = 10.0;     // s an obstacle is kept after it was last seen
  double clear_margin = 0.05;    // m a ray must reach beyond a remembered obstacle to delete it
  double max_distance = 2.0;     // m from the footprint: farther points/obstacles are ignored
  bool widen_by_ray_gap = true;  // add half the ray spacing at the cluster's range to its radius

  // Empty when valid, else "key: what is wrong". The constructor requires a valid config.
  std::string_view validate() const noexcept;
};

struct ObstacleMemoryCounters {
  std::uint64_t scans = 0;               // integrate() calls
  std::uint64_t points_in = 0;           // rays turned into points within max_distance
  std::uint64_t points_confirmed = 0;    // of those, inside a remembered obstacle (refreshing it)
  std::uint64_t rays_ignored = 0;        // invalid, NaN/Inf, out of the sensor's range
  std::uint64_t clusters = 0;            // clusters made from the points not yet covered
  std::uint64_t merged = 0;              // clusters merged into a remembered obstacle
  std::uint64_t cleared_free_space = 0;  // remembered obstacles a scan looked through
  std::uint64_t expired = 0;             // not seen for memory_time
  std::uint64_t dropped_distance = 0;    // remembered ones now beyond max_distance
  std::uint64_t dropped_capacity = 0;    // obstacles over max_points (the farthest)
  std::uint64_t unordered_scans = 0;     // scans whose azimuths do not increase: no clearing
};

class ObstacleMemory {
 public:
  // config must have passed validate() (checked at init by the caller); out-of-range values are
  // clamped into range here rather than trusted.
  explicit ObstacleMemory(const ObstacleMemoryConfig& config = {}) noexcept;

  // Adds a scan taken at base pose base_at_scan (world frame). Rays are expected in increasing
  // azimuth (as the URG and the simulator deliver them); otherwise the scan only adds, never
  // clears. Time for expiry is scan.stamp_ns.
  void integrate(const hal::RangeReading& scan, const control::RobotModel& model,
                 const control::BasePose& base_at_scan) noexcept;

  // Forgets what has not been seen for memory_time by now_ns (integrate() does this itself; this
  // is for a scanner that has stopped delivering).
  void expire(std::int64_t now_ns) noexcept;

  // Copies at most out.size() remembered obstacles into out, nearest to the footprint at base_now
  // first (ties in memory order). Returns how many. The footprint is the model's of the last
  // integrate() (before the first one the memory is empty).
  int nearest(std::span<control::CircleObstacle> out,
              const control::BasePose& base_now) const noexcept;

  void clear() noexcept { count_ = 0; }
  int size() const noexcept { return count_; }
  const ObstacleMemoryCounters& counters() const noexcept { return counters_; }
  const ObstacleMemoryConfig& config() const noexcept { return config_; }

 private:
  struct Entry {
    control::CircleObstacle ob;
    std::int64_t last_seen_ns = 0;
  };
  struct Cluster {
    control::CircleObstacle ob;
    double distance = 0.0;  // footprint distance at the scan's pose (centre's minus radius)
    std::int64_t stamp_ns = 0;
    bool merged = false;
  };

  int make_clusters(const hal::RangeReading& scan, const control::RobotModel& model,
                    const control::BasePose& pose) noexcept;
  void clear_by_free_space(const hal::RangeReading& scan, const control::RobotModel& model,
                           const control::BasePose& pose) noexcept;
  void merge_clusters(int n_clusters) noexcept;
  void keep_nearest(int n_clusters, const control::BasePose& pose, std::int64_t stamp_ns) noexcept;
  double distance(const control::BasePose& pose, const control::CircleObstacle& ob) const noexcept;

  ObstacleMemoryConfig config_;
  double hx_ = 0.0;  // footprint half-sizes of the last integrate()
  double hy_ = 0.0;
  std::array<Entry, control::kMaxObstacles> entries_{};
  int count_ = 0;
  std::array<Cluster, hal::kMaxRangeRays> clusters_{};  // scratch of integrate()
  ObstacleMemoryCounters counters_{};
};

// Footprint signed distance of a circle obstacle with the base at pose (negative: overlapping):
// the quantity of the controller's base-obstacle row.
double footprint_distance(const control::RobotModel& model, const control::BasePose& pose,
                          const control::CircleObstacle& ob) noexcept;

}  // namespace orbit::fw
