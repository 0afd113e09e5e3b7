// The robot's configuration and everything the constraint rows need from it, computed once per
// cycle (the rows then only read it). World frame w: z up, the floor is z = 0.
#pragma once

#include "orbit/control/whole_body.hpp"

namespace orbit::control {

// q = (arm angles, base pose): the controller's state (DESIGN §4).
struct RobotState {
  ArmVector q = ArmVector::Zero();
  BasePose base;
};

// Workspace of one cycle's kinematics. The camera frame {e} has its x-axis on the optical axis.
struct KinematicState {
  BasePose base;
  ArmWorkspace arm;
  Eigen::Isometry3d T_w_b = Eigen::Isometry3d::Identity();  // base_link in world
  Eigen::Isometry3d T_w_e = Eigen::Isometry3d::Identity();  // wrist camera in world
  WholeBodyJacobian J_e_w = WholeBodyJacobian::Zero();      // camera origin, world axes
};

// Fills ks for state s. Needs a finite s (configuration_check.hpp); never allocates.
void compute_kinematic_state(const RobotModel& model, const RobotState& s,
                             KinematicState& ks) noexcept;

// The state after moving along u for a time h with q̇ = (u_arm, R(θ)(vx, vy), wz), to first order.
// The finite-difference tests and the lockstep estimator use it.
RobotState advance(const RobotState& s, const ControlVector& u, double h) noexcept;

}  // namespace orbit::control
