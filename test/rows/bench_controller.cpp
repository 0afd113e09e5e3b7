// One controller step (kinematics + rows + QP) on the orbit task, as the firmware runs it.
#include <benchmark/benchmark.h>

#include <numbers>

#include "orbit/control/whole_body_controller.hpp"
#include "youbot_test_model.hpp"

namespace {

using namespace orbit::control;

void BM_WholeBodyControllerOrbitStep(benchmark::State& state) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  RobotModel model;
  model.arm = test::youbot_arm_model();
  model.base = {0.0475, 0.235, 0.15};
  model.base_link_height = 0.0815;
  model.footprint = {0.58, 0.38};
  ControllerParams params;
  params.q_weight << 1, 1, 1, 1, 1, 4, 4, 2;
  params.altitude_points[0] = model.arm.link5_to_camera.translation();
  params.altitude_points[1] = Eigen::Vector3d(0, 0, 0.09);
  params.altitude_point_count = 2;
  WholeBodyController controller(model, params);
  RobotState s;
  s.q << 170 * kDeg, 105 * kDeg, -76 * kDeg, 62.5 * kDeg, 167.5 * kDeg;
  ControlInput in;
  KinematicState ks;
  compute_kinematic_state(model, s, ks);
  in.pivot_w = ks.T_w_e * Eigen::Vector3d(0.5, 0.05, 0.05);
  in.pivot_valid = true;
  in.orbit.vy = 0.1;
  // Scanner-like obstacle points: an arc of 32 points 1 m to the left of the base.
  in.obstacle_count = 32;
  for (int i = 0; i < in.obstacle_count; ++i) {
    in.obstacles[i].p_w = Eigen::Vector2d(-0.8 + 0.05 * i, 1.0);
  }
  controller.reset(s, in);
  for (auto _ : state) {
    const ControlOutput& out = controller.step(s, in);
    s = advance(s, out.u, params.period);
    benchmark::DoNotOptimize(out.u.data());
  }
}
BENCHMARK(BM_WholeBodyControllerOrbitStep);

}  // namespace

BENCHMARK_MAIN();
