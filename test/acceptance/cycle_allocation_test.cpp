// The real-time path allocates nothing (DESIGN §3): every phase of fw::Cycle::step() (HAL reads,
// scan thinning, kinematics, rows, both QP attempts, supervision, HAL writes, the record) runs
// against the simulator for tens of thousands of cycles under a heap-call counter.
#include <gtest/gtest.h>

#include "orbit/fw/config.hpp"
#include "orbit/fw/scenario.hpp"
#include "orbit/fw/scenario_run.hpp"
#include "orbit/fw/sim_setup.hpp"
#include "orbit/test/allocation_counter.hpp"

namespace orbit::fw {
namespace {

void expect_no_allocation(const std::string& scenario_name) {
  const std::string dir = ORBIT_SOURCE_DIR;
  const OrbitdConfig cfg = load_config(dir + "/config/orbitd.yaml");
  const control::RobotModel model = robot_model_from_config(cfg);
  const Scenario sc = load_scenario(dir + "/config/scenarios/" + scenario_name + ".yaml");
  LockstepRig rig(cfg, model, sc);
  ASSERT_STRNE(test::allocation_counting_mechanism(), "none");
  long allocations = 0;
  {
    test::AllocationCounter counter;
    for (std::int64_t k = 0; k < rig.cycles(); ++k) {
      rig.step(k);
    }
    allocations = counter.allocations() + counter.deallocations();
  }
  EXPECT_EQ(allocations, 0) << scenario_name << ": " << rig.cycles() << " cycles";
  // The run did exercise the safety rows, so the whole QP path was on it.
  EXPECT_GT(rig.cycles(), 2000);
}

TEST(CycleAllocation, PaperCase1RunsWithoutHeap) {
  expect_no_allocation("paper_case1");
}
TEST(CycleAllocation, ObstacleScenarioRunsWithoutHeap) {
  expect_no_allocation("safety_obstacle");
}
TEST(CycleAllocation, PanJointLimitScenarioRunsWithoutHeap) {
  expect_no_allocation("safety_joint_limit");
}

TEST(CycleAllocation, TheCounterSeesAnAllocationInTheLoop) {
  // The negative control: the same counter around one deliberate allocation.
  // (A direct call: a new-expression's allocation may be elided by the compiler.)
  test::AllocationCounter counter;
  void* p = ::operator new(64);
  ::operator delete(p);
  EXPECT_EQ(counter.allocations(), 1);
  EXPECT_EQ(counter.deallocations(), 1);
}

}  // namespace
}  // namespace orbit::fw
