// Whole-body kinematics of the mobile manipulator: base pose in the world and the 6x8 Jacobian
// of a point on arm_link_5 (usually the wrist camera) for u = (qd1..qd5, vx, vy, wz).
//
// Frames: world w (z up, the floor is z = 0), base_link b, BasePose = (x, y, theta) of base_link
// in w; base_link sits base_link_height above the floor and is never tilted. The base velocities
// vx, vy, wz are in base axes: the pose evolves as (xd, yd) = R(theta) (vx, vy), thetad = wz.
//
// What the rows mean: rows 0-2 are the velocity of the point p (rigidly attached to arm_link_5)
// with respect to the world, rows 3-5 the angular velocity of arm_link_5 with respect to the
// world. Both are *absolute* velocities; the two variants differ only in the axes they are
// written in:
//   - "base frame" (J_b): the world-relative velocities expressed in base_link axes, i.e.
//     R_b_w^T * d/dt(p_w) and R_b_w^T * omega_w. Not the velocity relative to the moving base.
//     J_b = [J_arm, J_base] with J_base = [e_x, e_y, e_z x p_b ; 0, 0, e_z] (p_b = p in base_link).
//   - "world frame" (J_w): the same in world axes, J_w = diag(R_b_w, R_b_w) J_b. This is the
//     paper's J = [Ad J_arm, J_base]: for a point velocity (not a spatial twist at the world
//     origin) the adjoint reduces to the rotation because the reference point moves with p.
#pragma once

#include "orbit/control/arm_kinematics.hpp"

namespace orbit::control {

// Pose of base_link in the world: translation (x, y, base_link_height), rotation theta about z.
Eigen::Isometry3d base_link_in_world(const BasePose& pose, double base_link_height) noexcept;

// Rotation of base_link in the world (about z by theta).
Eigen::Matrix3d base_rotation_in_world(const BasePose& pose) noexcept;

// J_b of the point p_base (in base_link) rigidly attached to arm_link_5. Needs a prior
// arm_forward_kinematics on ws.
void whole_body_jacobian_base(const ArmWorkspace& ws, const Eigen::Vector3d& p_base,
                              WholeBodyJacobian& J) noexcept;

// J_w of the same point for the base at pose.
void whole_body_jacobian_world(const ArmWorkspace& ws, const BasePose& pose,
                               const Eigen::Vector3d& p_base, WholeBodyJacobian& J) noexcept;

// Shorthands for the wrist camera frame origin.
void whole_body_camera_jacobian_base(const ArmWorkspace& ws, WholeBodyJacobian& J) noexcept;
void whole_body_camera_jacobian_world(const ArmWorkspace& ws, const BasePose& pose,
                                      WholeBodyJacobian& J) noexcept;

}  // namespace orbit::control
