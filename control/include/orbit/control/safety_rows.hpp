// Safety rows: the hard inequalities of the controller's QP, each a function f(q) with the
// bound f ≥ b, imposed in feedback form ḟ ≥ −k (f − b) (paper eq. 5; DESIGN §4).
#pragma once

#include "orbit/control/footprint_distance.hpp"
#include "orbit/control/kinematic_state.hpp"
#include "orbit/control/row.hpp"

namespace orbit::control {

// Height above the floor of a point rigidly attached to arm_link_5 (given in arm_link_5's frame),
// e.g. the camera origin or a fingertip (paper f4, measured from the floor, not from the base).
RowValue point_altitude(const KinematicState& ks, const Eigen::Vector3d& p_link5) noexcept;

// Signed planar distance from the base footprint (rectangle, half sizes hx, hy, centred on
// base_link) to a vertical cylinder of radius `radius` at p_w (radius 0: a point obstacle).
// Only the base columns of the gradient are non-zero.
RowValue base_circle_distance(const BasePose& base, double hx, double hy,
                              const Eigen::Vector2d& p_w, double radius) noexcept;

// Signed planar distance from the base footprint to a convex polygon on the floor (world frame),
// e.g. the object's footprint: the nearest of every polygon vertex to the rectangle and every
// rectangle corner to the polygon (exact for convex shapes that do not overlap).
RowValue base_polygon_distance(const BasePose& base, double hx, double hy,
                               const ConvexPolygon& polygon_w) noexcept;

}  // namespace orbit::control
