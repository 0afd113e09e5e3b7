#include "orbit/fw/run_log.hpp"

#include "orbit/fw/safety_text.hpp"

namespace orbit::fw {

RunLogContext run_log_context(const Scenario& sc, std::int64_t t0_ns) {
  return {t0_ns, sc.z_min, sc.r_r};
}

void write_run_log_header(std::ostream& os) {
  os << "t,r,r_d,view_err,roll_err,altitude,z_min,obstacle_dist,r_r,"
        "qd1,qd2,qd3,qd4,qd5,vx,vy,wz,cmd_vy,cmd_vz,ee_vy,ee_vz,qp_status,qp_iter,active,"
        "mode,q1,q2,q3,q4,q5,x,y,theta,sensed_obstacle_dist,min_point_altitude,"
        "cmd_vx,cmd_wx,cmd_wy,cmd_wz,ee_vx,ee_wx,ee_wy,ee_wz,"
        "stop_reasons,fallback,safety_saturated,obstacle_points,"
        "t_sample_ns,t_estimate_ns,t_control_ns,t_supervise_ns,t_actuate_ns,t_record_ns,"
        "state,fault_causes,drive_faults,wake_latency_ns,overrun_streak,qp_fallbacks,"
        "arm_feedback_missed,base_feedback_missed,cmd_t,engaged,"
        "pivot_x,pivot_y,pivot_z,pivot_estimated,object_confident,object_lost\n";
}

void write_run_log_row(std::ostream& os, const CycleRecord& rec, const RunLogContext& context,
                       double true_obstacle) {
  const double t = 1e-9 * static_cast<double>(rec.t_ns - context.t0_ns);
  const control::ControlOutput& c = rec.control;
  const bool orbit = rec.command.mode == control::ControlMode::orbit;
  os << t << ',' << rec.r << ',' << c.orbit.r_d << ',' << rec.view_error << ',' << rec.roll_error
     << ',' << rec.camera_altitude << ',' << context.z_min << ',' << true_obstacle << ','
     << context.r_r;
  for (int i = 0; i < control::kDofs; ++i) {
    os << ',' << rec.u(i);
  }
  const double cmd_vy = orbit ? rec.command.orbit.vy : rec.command.pan(1);
  const double cmd_vz = orbit ? rec.command.orbit.vz : rec.command.pan(2);
  os << ',' << cmd_vy << ',' << cmd_vz << ',' << c.camera_twist_e(1) << ',' << c.camera_twist_e(2)
     << ',' << to_string(c.status) << ',' << c.iterations << ',';
  char text[64];
  for (int i = 0; i < c.n_active; ++i) {
    describe(c.active[static_cast<std::size_t>(i)], text, sizeof text);
    os << (i ? ";" : "") << text;
  }
  os << ',' << (orbit ? "orbit" : "pan");
  for (int i = 0; i < control::kArmJoints; ++i) {
    os << ',' << rec.state.q(i);
  }
  os << ',' << rec.state.base.x << ',' << rec.state.base.y << ',' << rec.state.base.theta << ','
     << c.min_obstacle_distance << ',' << c.min_altitude;
  os << ',' << (orbit ? 0.0 : rec.command.pan(0)) << ',' << (orbit ? 0.0 : rec.command.pan(3))
     << ',' << (orbit ? 0.0 : rec.command.pan(4)) << ',' << (orbit ? 0.0 : rec.command.pan(5));
  os << ',' << c.camera_twist_e(0) << ',' << c.camera_twist_e(3) << ',' << c.camera_twist_e(4)
     << ',' << c.camera_twist_e(5);
  os << ',' << rec.stop_reasons << ',' << (c.fallback ? 1 : 0) << ','
     << (c.safety_saturated ? 1 : 0) << ',' << rec.obstacle_count;
  for (std::int64_t ns : rec.phase_ns) {
    os << ',' << ns;
  }
  os << ',' << to_string(rec.supervisor_state) << ',' << rec.fault_causes << ',' << rec.drive_faults
     << ',' << rec.loop.wake_latency_ns << ',' << rec.loop.overrun_streak << ','
     << rec.counters.qp_fallbacks << ',' << rec.counters.arm_feedback_missed << ','
     << rec.counters.base_feedback_missed;
  // When the command this cycle used was issued (arrived, for a network or gamepad command), on
  // the same time base as t: the command-to-setpoint latency is read off these.
  os << ',' << 1e-9 * static_cast<double>(rec.command.stamp_ns - context.t0_ns) << ','
     << (rec.command.engaged ? 1 : 0);
  os << ',' << rec.pivot_w.x() << ',' << rec.pivot_w.y() << ',' << rec.pivot_w.z() << ','
     << (rec.pivot_estimated ? 1 : 0) << ',' << (rec.object_confident ? 1 : 0) << ','
     << (rec.object_lost ? 1 : 0);
  os << '\n';
}

}  // namespace orbit::fw
