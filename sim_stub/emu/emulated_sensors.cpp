#include "emulated_sensors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <stdexcept>
#include <vector>

#include "orbit/control/arm_kinematics.hpp"
#include "orbit/fw/config.hpp"
#include "orbit/fw/config_error.hpp"
#include "orbit/fw/controller_setup.hpp"
#include "orbit/fw/depthd/depth_pipeline.hpp"
#include "orbit/fw/scenario.hpp"
#include "orbit/fw/scenario_run.hpp"
#include "orbit/fw/sim_setup.hpp"
#include "orbit/hal/depth/depth_socket.hpp"
#include "orbit/sim/depth_image.hpp"
#include "orbit/sim/emulated_robot_pose.hpp"
#include "orbit/sim/scene.hpp"
#include "orbit/sim/scene_scan_source.hpp"
#include "orbit/sim/scip_emulator.hpp"
#include "orbit/sim/scip_pty_server.hpp"

namespace orbit::emu {

namespace {

constexpr std::int64_t kNever = sim::EmulatorParticipant::kNever;

std::int64_t at_ns(std::int64_t start_ns, double s) {
  return s < 0.0 ? kNever : start_ns + std::llround(s * 1e9);
}

// Steps the pose at a fixed rate between sensor events (the odometry's integration step).
class PoseTicker final : public sim::EmulatorParticipant {
 public:
  PoseTicker(sim::EmulatedRobotPose& pose, std::int64_t start_ns)
      : pose_(pose), next_(start_ns + EmulatedSensors::kPoseStepNs) {}
  std::int64_t next_event_ns() const noexcept override { return next_; }
  void on_time(std::int64_t now_ns) override {
    pose_.step(now_ns);
    while (next_ <= now_ns) {
      next_ += EmulatedSensors::kPoseStepNs;
    }
  }

 private:
  sim::EmulatedRobotPose& pose_;
  std::int64_t next_;
};

// The laser's pty plus its scheduled faults.
class ScipParticipant final : public sim::EmulatorParticipant {
 public:
  ScipParticipant(sim::ScipPtyServer& server, sim::ScipEmulator& emu,
                  const sim::EmulatedSensorOptions& o, std::int64_t start_ns)
      : server_(server),
        emu_(emu),
        stall_at_(at_ns(start_ns, o.scip_stall_at)),
        stall_for_ns_(std::llround(o.scip_stall_for * 1e9)),
        unplug_at_(at_ns(start_ns, o.scip_unplug_at)),
        replug_after_ns_(o.scip_replug_after < 0 ? -1 : std::llround(o.scip_replug_after * 1e9)) {}
  int fd() const noexcept override { return server_.fd(); }
  bool wants_write() const noexcept override { return server_.wants_write(); }
  void on_readable(std::int64_t now_ns) override { server_.on_readable(now_ns); }
  void on_writable(std::int64_t now_ns) override { server_.on_readable(now_ns); }
  std::int64_t next_event_ns() const noexcept override {
    return std::min({server_.next_event_ns(), stall_at_, unplug_at_});
  }
  void on_time(std::int64_t now_ns) override {
    if (now_ns >= stall_at_) {
      stall_at_ = kNever;
      emu_.stall_for(stall_for_ns_);
    }
    if (now_ns >= unplug_at_) {
      unplug_at_ = kNever;
      server_.request_unplug(replug_after_ns_);
    }
    server_.on_time(now_ns);
  }

 private:
  sim::ScipPtyServer& server_;
  sim::ScipEmulator& emu_;
  std::int64_t stall_at_;
  std::int64_t stall_for_ns_;
  std::int64_t unplug_at_;
  std::int64_t replug_after_ns_;
};

}  // namespace

struct EmulatedSensors::Impl final : sim::EmulatorParticipant {
  Impl(sim::TmclEmulator& emu, const sim::EmulatedSensorOptions& o,
       const std::string& default_config, std::int64_t start)
      : options(o),
        cfg(fw::load_config(o.config_path.empty() ? default_config : o.config_path)),
        model(fw::robot_model_from_config(cfg)),
        scenario(fw::load_scenario(o.scenario_path)),
        scene(fw::scene_from(scenario)),  // what orbitd's simulator would see
        pose(emu, model.base, model.base_link_height, scenario.base, scenario.q),
        ticker(pose, start),
        start_ns(start) {
    if (!o.scip_link.empty()) {
      sim::ScipEmulatorConfig sc;  // URG-04LX, 100 ms
      scan_source =
          std::make_unique<sim::SceneScanSource>(scene, sc.params, [this](std::int64_t t_ns) {
            pose.step(t_ns);
            return pose.base_in_world() * model.base_to_laser;
          });
      scip = std::make_unique<sim::ScipEmulator>(sc, scan_source.get(), start);
      scip->set_checksum_every(o.scip_checksum_every);
      scip->set_truncate_every(o.scip_truncate_every);
      pty = std::make_unique<sim::ScipPtyServer>(*scip, o.scip_link);
      scip_participant = std::make_unique<ScipParticipant>(*pty, *scip, o, start);
    }
    if (!o.depth_socket.empty()) {
      constexpr double kHfov = 58.0 * std::numbers::pi / 180.0;  // PrimeSense Carmine / Xtion
      constexpr double kVfov = 45.0 * std::numbers::pi / 180.0;
      camera = sim::depth_camera_from_fov(kDepthWidth, kDepthHeight, kHfov, kVfov);
      camera.min_range = cfg.sensors.wrist_depth.range_min;
      camera.max_range = cfg.sensors.wrist_depth.range_max;
      fw::DepthPipelineConfig pc;
      pc.estimator = fw::object_estimator_config_from(cfg);
      pc.session = fw::new_depth_session();  // as orbit-depthd: a restart is a new session
      pipeline = std::make_unique<fw::DepthPipeline>(
          pc, fw::intrinsics_from_fov(kDepthWidth, kDepthHeight, kHfov, kVfov), kDepthWidth,
          kDepthHeight);
      // Ray-cast only the ROI plan's bounding box: the pipeline reads nothing else.
      const fw::RayPlan& plan = pipeline->plan();
      window = {kDepthWidth, kDepthHeight, 0, 0};
      for (int i = 0; i < plan.count; ++i) {
        const auto k = static_cast<std::size_t>(i);
        window.u_begin = std::min(window.u_begin, plan.u[k]);
        window.v_begin = std::min(window.v_begin, plan.v[k]);
        window.u_end = std::max(window.u_end, plan.u[k] + 1);
        window.v_end = std::max(window.v_end, plan.v[k] + 1);
      }
      frame.assign(static_cast<std::size_t>(kDepthWidth) * static_cast<std::size_t>(kDepthHeight),
                   0);
      sender = std::make_unique<hal::DepthSocketSender>(o.depth_socket);
      next_frame_ns = start;
      depth_stop_ns = at_ns(start, o.depth_stop_at);
    }
  }

  // The depth camera as a participant. A frame is rendered in slices of kSliceRows rows, one per
  // wake-up, so the loop answers TMCL requests in between (orbitd's reply deadline is 1.5 ms; a
  // whole ROI takes ~2 ms). Every slice uses the pose and stamp of the frame's first one.
  static constexpr int kSliceRows = 16;
  std::int64_t next_event_ns() const noexcept override {
    return slice_v < window.v_end ? 0 : next_frame_ns;
  }
  void on_time(std::int64_t now_ns) override {
    const std::int64_t t0 = sim::monotonic_now_ns();
    if (slice_v >= window.v_end) {  // a new frame
      if (now_ns >= depth_stop_ns) {
        next_frame_ns = kNever;
        depth_stopped = true;
        return;
      }
      pose.step(now_ns);
      control::arm_forward_kinematics(model.arm, pose.q(), fk);
      frame_T_w_e = pose.base_in_world() * fk.camera;
      frame_stamp_ns = now_ns;  // render time: the pose's time
      slice_v = window.v_begin;
    }
    // The slice as a camera of its own: rows [v0, v1) of the frame, principal point shifted.
    const int v0 = slice_v;
    const int v1 = std::min(v0 + kSliceRows, window.v_end);
    sim::DepthCamera slice = camera;
    slice.height = v1 - v0;
    slice.cy = camera.cy - v0;
    sim::PixelWindow w = window;
    w.v_begin = 0;
    w.v_end = slice.height;
    const auto offset = static_cast<std::size_t>(v0) * static_cast<std::size_t>(kDepthWidth);
    const auto size =
        static_cast<std::size_t>(slice.height) * static_cast<std::size_t>(kDepthWidth);
    sim::render_depth_image(scene, frame_T_w_e, slice, sim::DepthImageNoise{}, rng,
                            std::span<std::uint16_t>(frame.data() + offset, size), w);
    slice_v = v1;
    if (slice_v >= window.v_end) {
      fw::DepthFrameView view;
      view.pixels = frame.data();
      view.width = kDepthWidth;
      view.height = kDepthHeight;
      view.stride = kDepthWidth;
      view.stamp_ns = frame_stamp_ns;
      const hal::DepthPacket& p = pipeline->process(view, true, frames_missed);
      sender->send(p);
      ++frames;
      confident += p.measurement.confident ? 1 : 0;
      next_frame_ns += kDepthPeriodNs;
      while (next_frame_ns <= now_ns) {  // late: skip the missed frames, as a camera drops them
        next_frame_ns += kDepthPeriodNs;
        ++frames_missed;
      }
    }
    const std::int64_t dt = sim::monotonic_now_ns() - t0;
    work_ns += dt;
    max_slice_ns = std::max(max_slice_ns, dt);
  }

  sim::EmulatedSensorOptions options;
  fw::OrbitdConfig cfg;
  control::RobotModel model;
  fw::Scenario scenario;
  sim::Scene scene;
  sim::EmulatedRobotPose pose;
  PoseTicker ticker;
  std::int64_t start_ns;
  // Laser.
  std::unique_ptr<sim::SceneScanSource> scan_source;
  std::unique_ptr<sim::ScipEmulator> scip;
  std::unique_ptr<sim::ScipPtyServer> pty;
  std::unique_ptr<ScipParticipant> scip_participant;
  // Wrist depth.
  sim::DepthCamera camera{};
  sim::PixelWindow window{};
  std::unique_ptr<fw::DepthPipeline> pipeline;
  std::unique_ptr<hal::DepthSocketSender> sender;
  std::vector<std::uint16_t> frame;
  control::ArmWorkspace fk{};
  sim::Rng rng{};
  std::int64_t next_frame_ns = kNever;
  std::int64_t depth_stop_ns = kNever;
  bool depth_stopped = false;
  std::uint64_t frames = 0;
  std::uint64_t confident = 0;
  std::uint32_t frames_missed = 0;
  std::int64_t work_ns = 0;
  std::int64_t max_slice_ns = 0;
  int slice_v = 1 << 30;  // next row to render; >= window.v_end: no frame in progress
  Eigen::Isometry3d frame_T_w_e = Eigen::Isometry3d::Identity();
  std::int64_t frame_stamp_ns = 0;
};

EmulatedSensors::EmulatedSensors(sim::TmclEmulator& emu, const sim::EmulatedSensorOptions& options,
                                 const std::string& default_config, std::int64_t start_ns)
    : impl_(std::make_unique<Impl>(emu, options, default_config, start_ns)) {}

EmulatedSensors::~EmulatedSensors() = default;

bool EmulatedSensors::start(std::string* error) {
  return impl_->pty == nullptr || impl_->pty->start(error);
}

bool EmulatedSensors::add_to(sim::EmulatorServer& server) {
  bool ok = server.add_participant(&impl_->ticker);
  if (impl_->scip_participant) {
    ok = ok && server.add_participant(impl_->scip_participant.get());
  }
  if (impl_->pipeline) {
    ok = ok && server.add_participant(impl_.get());
  }
  return ok;
}

std::string EmulatedSensors::describe() const {
  std::string s;
  if (impl_->pty) {
    s += "laser " + impl_->pty->link_path() + " -> " + impl_->pty->slave_path();
  }
  if (impl_->pipeline) {
    s += std::string(s.empty() ? "" : ", ") + "depth " + impl_->options.depth_socket + " (" +
         std::to_string(impl_->pipeline->plan().count) + " rays)";
  }
  return s;
}

void EmulatedSensors::print_stats(std::FILE* out) const {
  const Impl& m = *impl_;
  std::fprintf(out, "pose steps %llu base %.4f %.4f %.4f\n",
               static_cast<unsigned long long>(m.pose.steps()), m.pose.base().x, m.pose.base().y,
               m.pose.base().theta);
  if (m.scip) {
    const sim::ScipEmulatorCounters& c = m.scip->counters();
    std::fprintf(
        out, "laser %s\n",
        sim::counters_line(c, m.pty->counters().unplugs, m.pty->counters().replugs).c_str());
  }
  if (m.pipeline) {
    const hal::DepthSenderCounters& c = m.sender->counters();
    std::fprintf(
        out,
        "depth frames %llu confident %llu missed %u sent %llu no_receiver %llu "
        "queue_full %llu errors %llu stopped %d mean_frame_ms %.3f max_slice_ms %.3f\n",
        static_cast<unsigned long long>(m.frames), static_cast<unsigned long long>(m.confident),
        m.frames_missed, static_cast<unsigned long long>(c.sent),
        static_cast<unsigned long long>(c.no_receiver),
        static_cast<unsigned long long>(c.queue_full), static_cast<unsigned long long>(c.errors),
        m.depth_stopped ? 1 : 0,
        m.frames > 0 ? 1e-6 * static_cast<double>(m.work_ns) / static_cast<double>(m.frames) : 0.0,
        1e-6 * static_cast<double>(m.max_slice_ns));
  }
  std::fflush(out);
}

}  // namespace orbit::emu
