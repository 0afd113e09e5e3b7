// A ScanSource that ray-casts the simulated scene: the emulated URG-04LX sees sim::Scene from the
// laser's world pose at the scan's time (a callback, so the lead can feed it the emulated robot's
// base pose composed with base_link -> laser). Step s looks along bearing (s - AFRT) * 2 pi / ARES
// in the laser's x-y plane (C-42-03320B §5, the bearing scip::to_ranges gives back). A hit
// nearer than DMIN or none within DMAX is "no return" (0).
#pragma once

#include <cstdint>
#include <functional>

#include <Eigen/Geometry>

#include "orbit/hal/scip/scip_codec.hpp"
#include "orbit/sim/scene.hpp"
#include "orbit/sim/scip_emulator.hpp"

namespace orbit::sim {

class SceneScanSource final : public ScanSource {
 public:
  using PoseFunction = std::function<Eigen::Isometry3d(std::int64_t t_ns)>;  // T_w_laser

  // `scene` must outlive the source.
  SceneScanSource(const Scene& scene, const hal::scip::Parameters& params, PoseFunction pose);

  void begin_scan(std::int64_t t_ns) override;
  std::uint32_t range_mm(std::uint32_t step, std::int64_t t_ns) override;

 private:
  const Scene& scene_;
  hal::scip::Parameters params_;
  PoseFunction pose_;
  Eigen::Isometry3d T_w_l_ = Eigen::Isometry3d::Identity();
};

}  // namespace orbit::sim
