// orbit-drive-emu's emulated range sensors: the base laser (SCIP 2.0 on a pty) and the wrist
// depth (orbit-depthd's datagrams), both seeing the scenario's scene from the emulated robot's
// true pose (EmulatedRobotPose over the same TmclEmulator), as EmulatorParticipants of the
// drive emulator's poll loop: one thread, so the sensors never race with the motors.
//
// Program code, not a library: it composes orbit_sim (scene, renderer), orbit_scip_emu,
// orbit_depthd (firmware: the real depth pipeline) and orbit_fw (config and scenario loaders).
//
// Wrist depth = orbit-depthd with the camera replaced by the renderer: every 1/30 s a 640 x 480
// frame of z-depth mm is rendered at the camera pose (base in world * arm FK camera, the URDF's
// wrist_camera frame) and run through fw::DepthPipeline exactly as orbit-depthd runs OpenNI2
// frames; the packet goes out on hal::DepthSocketSender with stamp = CLOCK_MONOTONIC at render
// time. Only the pixels of the pipeline's ROI plan are ray-cast (the rest of the frame stays 0;
// the pipeline reads nothing else), which keeps a frame at ~10^4 rays instead of 3 * 10^5.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "orbit/sim/tmcl_emulator.hpp"
#include "orbit/sim/tmcl_emulator_cli.hpp"
#include "orbit/sim/tmcl_emulator_server.hpp"

namespace orbit::emu {

class EmulatedSensors {
 public:
  static constexpr std::int64_t kPoseStepNs = 2'000'000;      // 500 Hz odometry integration
  static constexpr std::int64_t kDepthPeriodNs = 33'333'333;  // 30 Hz
  static constexpr int kDepthWidth = 640;
  static constexpr int kDepthHeight = 480;

  // Loads the config (default_config when options.config_path is empty) and the scenario, builds
  // the scene, the pose and the sensors. Throws std::exception (fw::ConfigError, ...) with a
  // message for the user. The arm's angles without arm modules: q_default.
  EmulatedSensors(sim::TmclEmulator& emu, const sim::EmulatedSensorOptions& options,
                  const std::string& default_config, std::int64_t start_ns);
  ~EmulatedSensors();
  EmulatedSensors(const EmulatedSensors&) = delete;
  EmulatedSensors& operator=(const EmulatedSensors&) = delete;

  // Creates the pty (and its symlink). False with *error set.
  bool start(std::string* error);
  // Registers the participants. False when the server has no room.
  bool add_to(sim::EmulatorServer& server);
  // Human-readable description for the ready banner (laser slave, depth path).
  std::string describe() const;
  void print_stats(std::FILE* out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace orbit::emu
