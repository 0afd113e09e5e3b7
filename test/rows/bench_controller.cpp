// One controller step (kinematics + rows + QP) on the orbit task, as the firmware runs it.
#include <benchmark/benchmark.h>

#include <numbers>

#include "orbit/control/whole_body_controller.hpp"
#include "test_robot.hpp"

namespace {

using namespace orbit::control;

void BM_WholeBodyControllerOrbitStep(benchmark::State& state) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  const RobotModel model = test::youbot_robot_model();
  const ControllerParams params = test::youbot_controller_params();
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
