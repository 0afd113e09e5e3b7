// The operator's task rows: orbit object (paper eqs. 7-9 and 12) and pan object.
// All take the cycle's KinematicState and the object point p_o_w (the orbit pivot, world frame).
#pragma once

#include <array>

#include "orbit/control/kinematic_state.hpp"
#include "orbit/control/row.hpp"

namespace orbit::control {

// f1 = ‖p_o − p_e‖: distance from the camera origin to the pivot. ḟ1 = −d̂ᵀ J_t u.
RowValue object_distance(const KinematicState& ks, const Eigen::Vector3d& p_o_w) noexcept;

// f2, written as the y and z components of the unit bearing s = R_e_wᵀ (p_o − p_e) / ‖p_o − p_e‖
// in {e}; both are 0 exactly when the object is on the optical axis (in front of the camera).
// The paper's scalar f2 = p·e_x − ‖p‖ has a vanishing gradient at its goal (DESIGN §4); these two
// rows do not. ṡ = (I − s sᵀ) R_e_wᵀ ([d]× J_ω − J_t) u / ‖d‖.
std::array<RowValue, 2> object_bearing(const KinematicState& ks,
                                       const Eigen::Vector3d& p_o_w) noexcept;

// f3 = e_z^w · e_y^e: the camera's y-axis leaves the horizontal plane when the view rolls about the
// line of sight. ḟ3 = (e_y^e × e_z^w)ᵀ J_ω u.
RowValue line_of_sight_roll(const KinematicState& ks) noexcept;

// The camera's twist expressed in {e} (rows: v_x, v_y, v_z, ω_x, ω_y, ω_z of {e} w.r.t. the
// world, in {e} axes): R_e_wᵀ J. Orbit uses rows 1 and 2 (paper f6); pan uses all six.
Eigen::Matrix<double, 6, kDofs> camera_twist_rows(const KinematicState& ks) noexcept;

// Angle between the optical axis and the line from the camera to p_o_w, rad (for logs and tests).
double view_error(const KinematicState& ks, const Eigen::Vector3d& p_o_w) noexcept;

}  // namespace orbit::control
