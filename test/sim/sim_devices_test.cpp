// The simulated HAL devices: range sensors against geometry, noise statistics, quantization,
// fault injection and run-to-run determinism.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "orbit/control/arm_kinematics.hpp"
#include "orbit/sim/lockstep_clock.hpp"
#include "orbit/sim/sim_arm.hpp"
#include "orbit/sim/sim_base.hpp"
#include "orbit/sim/sim_range_sensors.hpp"
#include "sim_test_model.hpp"

namespace orbit::sim {
namespace {

using test::ideal_config;
using test::youbot_model;

constexpr std::int64_t kMs = 1'000'000;

// ---------------------------------------------------------------------------------------------
// Base scanner

TEST(SimBaseScanner, RayLayoutIsTheUrg04lxScan) {
  Simulator sim(youbot_model());
  SimBaseScanner scanner(sim);
  hal::RangeReading r;
  ASSERT_EQ(scanner.read(r), hal::IoResult::ok);
  EXPECT_EQ(r.count, 683);
  EXPECT_NEAR(r.rays[0].azimuth, -std::numbers::pi * 2 / 3, 1e-12);
  EXPECT_NEAR(r.rays[682].azimuth, std::numbers::pi * 2 / 3, 1e-12);
  EXPECT_NEAR(r.rays[341].azimuth, 0.0, 1e-12);
  EXPECT_EQ(r.min_range, 0.02);
  EXPECT_EQ(r.max_range, 5.6);
  // An empty scene with the level laser: no returns at all (the floor is never reached).
  for (int i = 0; i < r.count; ++i) {
    EXPECT_FALSE(r.rays[static_cast<std::size_t>(i)].valid);
  }
}

TEST(SimBaseScanner, CylinderAtAKnownPoseMatchesTheGeometry) {
  SimConfig cfg;
  cfg.initial_pose = {0.5, -0.3, 0.4};
  Simulator sim(youbot_model(), cfg);
  SimBaseScanner scanner(sim);
  const Eigen::Isometry3d T_w_l = scanner.sensor_in_world();
  // The laser sits at base_to_laser (0.3, 0, -0.03) on the base at (x, y, base_link_height).
  const double th = 0.4;
  EXPECT_NEAR(T_w_l.translation().x(), 0.5 + 0.3 * std::cos(th), 1e-12);
  EXPECT_NEAR(T_w_l.translation().y(), -0.3 + 0.3 * std::sin(th), 1e-12);
  EXPECT_NEAR(T_w_l.translation().z(), youbot_model().base_link_height - 0.03, 1e-12);

  // A cylinder 2 m from the laser, 30 degrees to the left of the laser's x axis.
  const double D = 2.0;
  const double bearing = th + std::numbers::pi / 6;
  const double radius = 0.25;
  const Eigen::Vector2d o = T_w_l.translation().head<2>();
  const Eigen::Vector2d c = o + D * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
  ASSERT_EQ(sim.scene().add_cylinder({c.x(), c.y(), radius, 1.0}), SceneResult::ok);

  hal::RangeReading r;
  ASSERT_EQ(scanner.read(r), hal::IoResult::ok);
  const double half_width = std::asin(radius / D);  // angular radius seen from the laser
  int hits = 0;
  for (int i = 0; i < r.count; ++i) {
    const hal::RangeRay& ray = r.rays[static_cast<std::size_t>(i)];
    const double beta = ray.azimuth - std::numbers::pi / 6;  // offset from the centre bearing
    if (std::abs(std::abs(beta) - half_width) < 1e-6) {
      continue;  // tangent: either is right
    }
    ASSERT_EQ(ray.valid, std::abs(beta) < half_width) << "ray " << i;
    if (!ray.valid) {
      continue;
    }
    ++hits;
    // Law of cosines: the near intersection of a line at angle beta from the centre direction.
    const double expected =
        D * std::cos(beta) - std::sqrt(radius * radius - D * D * std::sin(beta) * std::sin(beta));
    EXPECT_NEAR(ray.range, expected, 1e-9) << "ray " << i;
    // And the hit point lies on the circle.
    const double a = th + ray.azimuth;
    const Eigen::Vector2d p = o + ray.range * Eigen::Vector2d(std::cos(a), std::sin(a));
    EXPECT_NEAR((p - c).norm(), radius, 1e-9);
  }
  // 2 asin(0.125) = 14.4 degrees at 0.3515 degrees per ray.
  EXPECT_NEAR(hits, 2 * half_width / (4 * std::numbers::pi / 3 / 682), 1.5);
}

TEST(SimBaseScanner, NewScanEvery100msStaleInBetween) {
  Simulator sim(youbot_model());
  LockstepClock clock(sim);
  SimBaseScanner scanner(sim);
  ASSERT_EQ(sim.scene().add_cylinder({2.0, 0.0, 0.2, kInfiniteHeight}), SceneResult::ok);
  hal::RangeReading r;
  int fresh = 0;
  std::int64_t last_stamp = -1;
  for (int cycle = 0; cycle < 250; ++cycle) {  // 1 s at 4 ms
    const hal::IoResult res = scanner.read(r);
    if (res == hal::IoResult::ok) {
      ++fresh;
      EXPECT_EQ(r.stamp_ns % (100 * kMs), 0);
      EXPECT_GT(r.stamp_ns, last_stamp);
      last_stamp = r.stamp_ns;
    } else {
      EXPECT_EQ(res, hal::IoResult::stale);
      EXPECT_EQ(r.stamp_ns, last_stamp);  // the previous reading, original stamp
    }
    clock.sleep_until_ns(clock.now_ns() + 4 * kMs);
  }
  EXPECT_EQ(fresh, 10);
  EXPECT_EQ(scanner.status().missed_replies, 0u);  // staleness between scans is not a fault
}

TEST(SimBaseScanner, SeesPointObstaclesAsPolesAndTiltedRaysSeeTheFloor) {
  control::RobotModel model = youbot_model();
  const double pitch = 10.0 * std::numbers::pi / 180.0;  // scan plane tilted down
  model.base_to_laser.linear() = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).matrix();
  Simulator sim(model);
  SimBaseScanner scanner(sim);
  hal::RangeReading r;
  ASSERT_EQ(scanner.read(r), hal::IoResult::ok);
  const double h = scanner.sensor_in_world().translation().z();
  for (int i = 0; i < r.count; ++i) {
    const hal::RangeRay& ray = r.rays[static_cast<std::size_t>(i)];
    const double down = std::sin(pitch) * std::cos(ray.azimuth);  // -z of the ray direction
    const double expected = down > 0 ? h / down : kNoHit;
    if (expected >= 0.02 && expected <= 5.6) {
      ASSERT_TRUE(ray.valid) << i;
      EXPECT_NEAR(ray.range, expected, 1e-9) << i;
    } else if (std::abs(expected - 5.6) > 1e-6) {
      EXPECT_FALSE(ray.valid) << i;
    }
  }

  // Level again: a point obstacle 1.5 m straight ahead of the laser reads 1.5 - pole radius.
  Simulator level(youbot_model());
  SimBaseScanner s2(level);
  const Eigen::Vector3d o = s2.sensor_in_world().translation();
  ASSERT_EQ(level.scene().add_point_obstacle({o.x() + 1.5, o.y()}), SceneResult::ok);
  ASSERT_EQ(s2.read(r), hal::IoResult::ok);
  EXPECT_TRUE(r.rays[341].valid);
  EXPECT_NEAR(r.rays[341].range, 1.5 - kPointPoleRadius, 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Wrist depth

TEST(SimWristDepth, CameraPoseFollowsTheArmAndTheBase) {
  SimConfig cfg;
  cfg.initial_q = test::forward_pose();
  cfg.initial_pose = {1.0, 2.0, -0.6};
  Simulator sim(youbot_model(), cfg);
  SimWristDepth wrist(sim);
  const Eigen::Isometry3d T = wrist.sensor_in_world();
  control::ArmWorkspace ws;
  control::arm_forward_kinematics(youbot_model().arm, cfg.initial_q, ws);
  const Eigen::Isometry3d ref = sim.base_in_world() * ws.camera;
  EXPECT_LE((T.matrix() - ref.matrix()).norm(), 1e-12);
  // In the forward pose the optical axis is the base's x axis (config/youbot.urdf's convention).
  EXPECT_NEAR(T.linear().col(0).x(), std::cos(-0.6), 1e-9);
  EXPECT_NEAR(T.linear().col(0).y(), std::sin(-0.6), 1e-9);
  EXPECT_NEAR(T.linear().col(0).z(), 0.0, 1e-9);
}

TEST(SimWristDepth, AxisAndFanRangesToACubeFaceMatchThePlaneIntersection) {
  SimConfig cfg;
  cfg.initial_q = test::forward_pose();
  cfg.initial_pose = {0.2, -0.1, 0.25};
  Simulator sim(youbot_model(), cfg);
  SimWristDepth wrist(sim);
  const Eigen::Isometry3d T = wrist.sensor_in_world();
  // A 0.3 m cube whose near face is 0.6 m ahead of the camera along its optical axis, yawed
  // with the base so the face is perpendicular to the (horizontal) axis.
  const double edge = 0.3;
  const Eigen::Vector3d axis = T.linear().col(0);
  const Eigen::Vector3d centre = T.translation() + (0.6 + edge / 2) * axis;
  ASSERT_EQ(sim.scene().set_cube({centre, edge, 0.25}), SceneResult::ok);
  hal::RangeReading r;
  ASSERT_EQ(wrist.read(r), hal::IoResult::ok);
  EXPECT_EQ(r.count, 25);  // the axis + a 5 x 5 fan without its centre
  EXPECT_EQ(r.rays[0].azimuth, 0.0);
  EXPECT_EQ(r.rays[0].elevation, 0.0);
  // Independent reference: intersect each ray with the face plane n.(p - f) = 0, f the face
  // centre, n its outward normal (-axis), and check the point is on the face square.
  const Eigen::Vector3d n = -Eigen::Vector3d(std::cos(0.25), std::sin(0.25), 0.0);
  const Eigen::Vector3d f = centre + n * edge / 2;
  double max_el = 0.0;
  for (int i = 0; i < r.count; ++i) {
    const hal::RangeRay& ray = r.rays[static_cast<std::size_t>(i)];
    const Eigen::Vector3d d = T.linear() * ray_direction(ray.azimuth, ray.elevation);
    const double t = n.dot(f - T.translation()) / n.dot(d);
    const Eigen::Vector3d p = T.translation() + t * d - f;
    ASSERT_LT(std::max(std::abs(p.z()), std::abs(p.head<2>().norm())), edge / 2);
    ASSERT_TRUE(ray.valid) << i;
    EXPECT_NEAR(ray.range, t, 1e-9) << i;
    max_el = std::max(max_el, std::abs(ray.elevation));
  }
  EXPECT_NEAR(r.rays[0].range, 0.6, 1e-9);
  EXPECT_NEAR(max_el, 5.0 * std::numbers::pi / 180.0, 1e-12);
}

TEST(SimWristDepth, ThirtyHertzSchedule) {
  Simulator sim(youbot_model());
  LockstepClock clock(sim);
  SimWristDepth wrist(sim);
  hal::RangeReading r;
  int fresh = 0;
  for (int cycle = 0; cycle < 250; ++cycle) {  // 1 s
    if (wrist.read(r) == hal::IoResult::ok) {
      ++fresh;
    }
    clock.sleep_until_ns(clock.now_ns() + 4 * kMs);
  }
  EXPECT_EQ(fresh, 30);  // slots 0..29 of 33.333 ms within [0, 1 s)
}

TEST(SimRangeSensorConfig, RejectsBadGeometry) {
  SimConfig cfg;
  cfg.scanner.count = hal::kMaxRangeRays + 1;
  Simulator a(youbot_model(), cfg);
  EXPECT_THROW(SimBaseScanner{a}, std::invalid_argument);
  cfg = SimConfig{};
  cfg.wrist.grid = 28;
  Simulator b(youbot_model(), cfg);
  EXPECT_THROW(SimWristDepth{b}, std::invalid_argument);
  cfg = SimConfig{};
  cfg.wrist.min_range = 5.0;
  Simulator c(youbot_model(), cfg);
  EXPECT_THROW(SimWristDepth{c}, std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Noise, quantization

// Gaussian sample statistics: the sample mean has std sigma/sqrt(N), the sample std has std
// ~ sigma/sqrt(2N). Bounds at 5 of those: a correct generator fails with probability < 1e-6 (and
// the seed is fixed, so the outcome is in fact reproducible); a 3 % error in the std fails.
void expect_gaussian(const std::vector<double>& e, double sigma) {
  const double n = static_cast<double>(e.size());
  double mean = 0.0;
  for (double x : e) {
    mean += x;
  }
  mean /= n;
  double var = 0.0;
  int within_one = 0;
  for (double x : e) {
    var += (x - mean) * (x - mean);
    if (std::abs(x) < sigma) {
      ++within_one;
    }
  }
  const double sd = std::sqrt(var / (n - 1));
  std::printf("[ measured ] noise: N %.0f, mean %.3g, sd %.5g (configured %.5g), P(|e|<sd) %.4f\n",
              n, mean, sd, sigma, within_one / n);
  EXPECT_LE(std::abs(mean), 5 * sigma / std::sqrt(n));
  EXPECT_LE(std::abs(sd - sigma), 5 * sigma / std::sqrt(2 * n)) << "sd " << sd;
  // Shape: P(|x| < sigma) = 0.6827 for a Gaussian (a uniform of the same std gives 0.577).
  const double p = within_one / n;
  EXPECT_NEAR(p, 0.6827, 5 * std::sqrt(0.6827 * 0.3173 / n));
}

TEST(SimNoise, ArmPositionNoiseHasTheConfiguredStd) {
  SimConfig cfg;
  cfg.arm_position_noise_std = 0.002;
  cfg.initial_q = test::forward_pose();
  Simulator sim(youbot_model(), cfg);
  SimArm arm(sim);
  std::vector<double> e;
  hal::ArmFeedback fb;
  for (int k = 0; k < 8000; ++k) {
    ASSERT_EQ(arm.read(fb), hal::IoResult::ok);
    for (int j = 0; j < 5; ++j) {
      e.push_back(fb.position[static_cast<std::size_t>(j)] - sim.q()[j]);
    }
  }
  expect_gaussian(e, 0.002);
}

TEST(SimNoise, RangeNoiseHasTheConfiguredStd) {
  SimConfig noisy;
  noisy.scanner.range_noise_std = 0.01;
  Simulator a(youbot_model(), noisy);
  Simulator b(youbot_model());  // the same scene without noise: the reference ranges
  for (Simulator* s : {&a, &b}) {
    ASSERT_EQ(s->scene().add_cylinder({54.0, 0.0, 50.0, kInfiniteHeight}), SceneResult::ok);
  }
  LockstepClock ca(a, 100 * kMs);
  LockstepClock cb(b, 100 * kMs);
  SimBaseScanner sa(a);
  SimBaseScanner sb(b);
  auto ra = std::make_unique<hal::RangeReading>();
  auto rb = std::make_unique<hal::RangeReading>();
  std::vector<double> e;
  for (int scan = 0; scan < 60; ++scan) {
    ASSERT_EQ(sa.read(*ra), hal::IoResult::ok);
    ASSERT_EQ(sb.read(*rb), hal::IoResult::ok);
    for (int i = 0; i < ra->count; ++i) {
      const auto is = static_cast<std::size_t>(i);
      ASSERT_EQ(ra->rays[is].valid, rb->rays[is].valid);
      if (rb->rays[is].valid) {
        e.push_back(ra->rays[is].range - rb->rays[is].range);
      }
    }
    ca.sleep_until_ns(ca.now_ns() + 100 * kMs);
    cb.sleep_until_ns(cb.now_ns() + 100 * kMs);
  }
  ASSERT_GT(e.size(), 10000u);
  expect_gaussian(e, 0.01);
}

TEST(SimNoise, SameSeedSameNoiseOtherSeedOtherNoise) {
  auto positions = [](std::uint64_t seed) {
    SimConfig cfg;
    cfg.arm_position_noise_std = 0.01;
    cfg.seed = seed;
    cfg.initial_q = test::forward_pose();
    Simulator sim(youbot_model(), cfg);
    SimArm arm(sim);
    std::vector<double> out;
    hal::ArmFeedback fb;
    for (int k = 0; k < 100; ++k) {
      (void)arm.read(fb);
      out.insert(out.end(), fb.position.begin(), fb.position.end());
    }
    return out;
  };
  EXPECT_EQ(positions(42), positions(42));
  EXPECT_NE(positions(42), positions(43));
}

TEST(SimQuantization, ReportedAnglesAreWholeTicks) {
  SimConfig cfg = ideal_config();
  cfg.quantize_encoders = true;
  cfg.initial_q = test::forward_pose();
  Simulator sim(youbot_model(), cfg);
  SimArm arm(sim);
  SimBase base(sim);
  ASSERT_EQ(base.enable(true), hal::IoResult::ok);
  ASSERT_EQ(base.write_twist(0.1, 0.05, 0.2), hal::IoResult::ok);
  ASSERT_EQ(arm.enable(true), hal::IoResult::ok);
  ASSERT_EQ(arm.write_velocity({0.01, -0.02, 0.03, 0.04, 0.05}), hal::IoResult::ok);
  hal::ArmFeedback af;
  hal::BaseFeedback bf;
  int rounded_away = 0;
  for (int k = 0; k < 200; ++k) {
    sim.step(kMs);
    ASSERT_EQ(arm.read(af), hal::IoResult::ok);
    for (int j = 0; j < 5; ++j) {
      const double res = cfg.arm_encoder_resolution[static_cast<std::size_t>(j)];
      const double ticks = af.position[static_cast<std::size_t>(j)] / res;
      EXPECT_NEAR(ticks, std::round(ticks), 1e-6);
      EXPECT_LE(std::abs(af.position[static_cast<std::size_t>(j)] - sim.q()[j]),
                res / 2 * (1 + 1e-9));
      if (af.position[static_cast<std::size_t>(j)] != sim.q()[j]) {
        ++rounded_away;
      }
    }
    ASSERT_EQ(base.read(bf), hal::IoResult::ok);
    for (int i = 0; i < 4; ++i) {
      const double ticks =
          bf.wheel_angle[static_cast<std::size_t>(i)] / cfg.wheel_encoder_resolution;
      EXPECT_NEAR(ticks, std::round(ticks), 1e-6);
      EXPECT_LE(std::abs(bf.wheel_angle[static_cast<std::size_t>(i)] - sim.wheel_angle()[i]),
                cfg.wheel_encoder_resolution / 2 * (1 + 1e-9));
    }
  }
  EXPECT_GT(rounded_away, 900);  // quantization really acted
  // Rounding to nearest, on the arm resolution of joint 1 (2 pi / (4000 * 156) rad).
  const double res = encoder_resolution(156.0);
  EXPECT_NEAR(res, 1.00695e-5, 1e-9);
  sim.set_arm_position(control::ArmVector(1000.49 * res, 1000.51 * res, -1000.49 * res, 0.1, 0.1));
  ASSERT_EQ(arm.read(af), hal::IoResult::ok);
  EXPECT_NEAR(af.position[0], 1000 * res, 1e-15);
  EXPECT_NEAR(af.position[1], 1001 * res, 1e-15);
  EXPECT_NEAR(af.position[2],
              -1000 * cfg.arm_encoder_resolution[2] *
                  std::round(1000.49 * res / cfg.arm_encoder_resolution[2]) / 1000,
              1e-15);
}

// ---------------------------------------------------------------------------------------------
// HAL semantics and fault injection

TEST(SimArmDevice, EnableRejectAndCommand) {
  Simulator sim(youbot_model(), ideal_config());
  SimArm arm(sim);
  EXPECT_EQ(arm.write_velocity({0.1, 0.1, -0.1, 0.1, 0.1}), hal::IoResult::not_enabled);
  EXPECT_EQ(sim.arm_command()[0], 0.0);
  ASSERT_EQ(arm.enable(true), hal::IoResult::ok);
  EXPECT_TRUE(arm.status().enabled);
  EXPECT_EQ(arm.write_velocity({0.1, 0.1, -0.1, 0.1, 0.1}), hal::IoResult::ok);
  EXPECT_EQ(arm.write_velocity({0.2, std::nan(""), 0, 0, 0}), hal::IoResult::rejected);
  EXPECT_EQ(arm.write_velocity({0.2, INFINITY, 0, 0, 0}), hal::IoResult::rejected);
  EXPECT_EQ(sim.arm_command()[0], 0.1);  // nothing was sent
  sim.step(10 * kMs);
  hal::ArmFeedback fb;
  ASSERT_EQ(arm.read(fb), hal::IoResult::ok);
  EXPECT_TRUE(fb.fresh);
  EXPECT_EQ(fb.stamp_ns, 10 * kMs);
  EXPECT_NEAR(fb.position[0], 1e-3, 1e-15);
  EXPECT_EQ(fb.velocity[0], 0.1);
  ASSERT_EQ(arm.enable(false), hal::IoResult::ok);  // releases: command 0
  EXPECT_EQ(sim.arm_command().norm(), 0.0);
}

TEST(SimFaults, ArmFeedbackDropoutRepeatsTheLastFeedback) {
  Simulator sim(youbot_model(), ideal_config());
  SimArm arm(sim);
  ASSERT_EQ(arm.enable(true), hal::IoResult::ok);
  ASSERT_EQ(arm.write_velocity({0.1, 0.1, -0.1, 0.1, 0.1}), hal::IoResult::ok);
  hal::ArmFeedback good;
  sim.step(4 * kMs);
  ASSERT_EQ(arm.read(good), hal::IoResult::ok);
  arm.drop_feedback(3);
  for (int k = 1; k <= 3; ++k) {
    sim.step(4 * kMs);
    hal::ArmFeedback fb;
    EXPECT_EQ(arm.read(fb), hal::IoResult::stale);
    EXPECT_FALSE(fb.fresh);
    EXPECT_EQ(fb.stamp_ns, good.stamp_ns);
    EXPECT_EQ(fb.position, good.position);
    EXPECT_EQ(arm.status().missed_replies, static_cast<std::uint32_t>(k));
  }
  sim.step(4 * kMs);
  hal::ArmFeedback fb;
  EXPECT_EQ(arm.read(fb), hal::IoResult::ok);
  EXPECT_EQ(fb.stamp_ns, 20 * kMs);
  EXPECT_EQ(arm.status().missed_replies, 0u);
  EXPECT_EQ(arm.status().total_missed_replies, 3u);
  // The robot kept moving while the feedback was missing.
  EXPECT_NEAR(fb.position[0], 0.1 * 0.020, 1e-15);
}

TEST(SimFaults, ArmDriveFaultsStopTheArmUntilReset) {
  SimConfig cfg;  // with lag and acceleration limits: the stop is a ramp, not a jump
  cfg.initial_q = test::forward_pose();
  Simulator sim(youbot_model(), cfg);
  SimArm arm(sim);
  ASSERT_EQ(arm.enable(true), hal::IoResult::ok);
  ASSERT_EQ(arm.write_velocity({0.3, -0.3, 0.3, 0.3, 0.3}), hal::IoResult::ok);
  for (int k = 0; k < 500; ++k) {
    sim.step(kMs);
  }
  ASSERT_GT(std::abs(sim.qd()[0]), 0.25);
  arm.set_drive_faults(hal::kFaultOverCurrent | hal::kFaultI2t);
  EXPECT_EQ(arm.status().faults, hal::kFaultOverCurrent | hal::kFaultI2t);
  EXPECT_EQ(arm.write_velocity({0.3, -0.3, 0.3, 0.3, 0.3}), hal::IoResult::fault);
  hal::ArmFeedback fb;
  EXPECT_EQ(arm.read(fb), hal::IoResult::fault);
  EXPECT_TRUE(fb.fresh);  // feedback still arrives
  sim.step(kMs);
  EXPECT_GT(std::abs(sim.qd()[0]), 0.2);  // decelerating, not stopped dead
  for (int k = 0; k < 1000; ++k) {
    sim.step(kMs);
  }
  EXPECT_LT(sim.qd().norm(), 1e-12);  // the lag's tail: e^{-t/tau}, never exactly 0
  EXPECT_EQ(arm.reset_faults(), hal::IoResult::ok);
  EXPECT_EQ(arm.status().faults, 0u);
  EXPECT_EQ(arm.read(fb), hal::IoResult::ok);
  EXPECT_EQ(arm.write_velocity({0.1, 0, 0, 0, 0}), hal::IoResult::ok);
}

TEST(SimFaults, FrozenJointThroughTheArm) {
  SimConfig cfg = ideal_config();
  cfg.initial_q = test::forward_pose();
  Simulator sim(youbot_model(), cfg);
  SimArm arm(sim);
  ASSERT_EQ(arm.enable(true), hal::IoResult::ok);
  arm.freeze_joint(0, true);
  ASSERT_EQ(arm.write_velocity({0.3, 0, 0, 0, 0}), hal::IoResult::ok);
  sim.step(100 * kMs);
  hal::ArmFeedback fb;
  EXPECT_EQ(arm.read(fb), hal::IoResult::ok);  // silently: no fault flag
  EXPECT_EQ(fb.position[0], cfg.initial_q[0]);
  EXPECT_EQ(fb.velocity[0], 0.0);
}

TEST(SimFaults, BaseDropoutFaultsAndRejection) {
  Simulator sim(youbot_model(), ideal_config());
  SimBase base(sim);
  EXPECT_EQ(base.write_twist(0.1, 0, 0), hal::IoResult::not_enabled);
  ASSERT_EQ(base.enable(true), hal::IoResult::ok);
  EXPECT_EQ(base.write_twist(0.1, std::nan(""), 0), hal::IoResult::rejected);
  ASSERT_EQ(base.write_twist(0.2, 0.0, 0.1), hal::IoResult::ok);
  sim.step(10 * kMs);
  hal::BaseFeedback good;
  ASSERT_EQ(base.read(good), hal::IoResult::ok);
  EXPECT_NEAR(good.vx, 0.2, 1e-12);
  EXPECT_NEAR(good.wz, 0.1, 1e-12);
  EXPECT_EQ(good.x, sim.base_pose().x);  // odometry is the true pose without noise
  base.drop_feedback(2);
  hal::BaseFeedback fb;
  sim.step(10 * kMs);
  EXPECT_EQ(base.read(fb), hal::IoResult::stale);
  EXPECT_FALSE(fb.fresh);
  EXPECT_EQ(fb.x, good.x);
  EXPECT_EQ(base.read(fb), hal::IoResult::stale);
  EXPECT_EQ(base.status().missed_replies, 2u);
  EXPECT_EQ(base.read(fb), hal::IoResult::ok);
  base.set_drive_faults(hal::kFaultCommTimeout);
  EXPECT_EQ(base.write_twist(0.2, 0, 0), hal::IoResult::fault);
  EXPECT_EQ(sim.wheel_command().norm(), 0.0);
  EXPECT_EQ(base.read(fb), hal::IoResult::fault);
  EXPECT_EQ(base.status().faults, static_cast<std::uint32_t>(hal::kFaultCommTimeout));
  EXPECT_EQ(base.reset_faults(), hal::IoResult::ok);
  EXPECT_EQ(base.write_twist(0.2, 0, 0), hal::IoResult::ok);
}

TEST(SimFaults, RangeSensorStaleNanAndNoReturn) {
  Simulator sim(youbot_model());
  LockstepClock clock(sim);
  ASSERT_EQ(sim.scene().add_cylinder({2.0, 0.0, 0.3, kInfiniteHeight}), SceneResult::ok);
  SimBaseScanner scanner(sim);
  hal::RangeReading r;
  ASSERT_EQ(scanner.read(r), hal::IoResult::ok);
  ASSERT_TRUE(r.rays[341].valid);
  const double good = r.rays[341].range;

  scanner.set_fault(RangeFault::stale);
  clock.sleep_until_ns(300 * kMs);
  EXPECT_EQ(scanner.read(r), hal::IoResult::stale);
  EXPECT_EQ(r.stamp_ns, 0);
  EXPECT_EQ(r.rays[341].range, good);
  EXPECT_EQ(scanner.status().missed_replies, 1u);

  scanner.set_fault(RangeFault::nan);
  EXPECT_EQ(scanner.read(r), hal::IoResult::ok);
  EXPECT_EQ(r.stamp_ns, 300 * kMs);
  EXPECT_TRUE(r.rays[341].valid);
  EXPECT_TRUE(std::isnan(r.rays[341].range));
  EXPECT_EQ(scanner.status().missed_replies, 0u);

  scanner.set_fault(RangeFault::no_return);
  clock.sleep_until_ns(400 * kMs);
  EXPECT_EQ(scanner.read(r), hal::IoResult::ok);
  for (int i = 0; i < r.count; ++i) {
    EXPECT_FALSE(r.rays[static_cast<std::size_t>(i)].valid);
  }

  scanner.set_fault(RangeFault::none);
  clock.sleep_until_ns(500 * kMs);
  EXPECT_EQ(scanner.read(r), hal::IoResult::ok);
  EXPECT_EQ(r.rays[341].range, good);
}

TEST(SimFaults, DriveWatchdogLatchesCommTimeout) {
  SimConfig cfg = ideal_config();
  cfg.drive_command_timeout_ns = 100 * kMs;  // GP 90 of the youBot drives
  cfg.initial_q = test::forward_pose();
  Simulator sim(youbot_model(), cfg);
  LockstepClock clock(sim);
  SimArm arm(sim);
  SimBase base(sim);
  ASSERT_EQ(arm.enable(true), hal::IoResult::ok);
  ASSERT_EQ(base.enable(true), hal::IoResult::ok);
  hal::ArmFeedback af;
  hal::BaseFeedback bf;
  // Fed every 4 ms for 1 s: never times out.
  for (int cycle = 0; cycle < 250; ++cycle) {
    ASSERT_EQ(arm.read(af), hal::IoResult::ok);
    ASSERT_EQ(base.read(bf), hal::IoResult::ok);
    ASSERT_EQ(arm.write_velocity({0.1, -0.1, 0.1, 0.1, 0.1}), hal::IoResult::ok);
    ASSERT_EQ(base.write_twist(0.1, 0.0, 0.0), hal::IoResult::ok);
    clock.sleep_until_ns(clock.now_ns() + 4 * kMs);
  }
  // The writes stop (last at t = 996 ms); reads go on. The first read more than 100 ms after it
  // (t = 1100 ms) sees the latched timeout.
  const std::int64_t last_write = clock.now_ns() - 4 * kMs;
  std::int64_t arm_fault_at = -1;
  std::int64_t base_fault_at = -1;
  for (int cycle = 0; cycle < 50; ++cycle) {
    if (arm.read(af) == hal::IoResult::fault && arm_fault_at < 0) {
      arm_fault_at = clock.now_ns();
    }
    if (base.read(bf) == hal::IoResult::fault && base_fault_at < 0) {
      base_fault_at = clock.now_ns();
    }
    clock.sleep_until_ns(clock.now_ns() + 4 * kMs);
  }
  EXPECT_EQ(arm_fault_at, last_write + 104 * kMs);
  EXPECT_EQ(base_fault_at, last_write + 104 * kMs);
  EXPECT_EQ(arm.status().faults, static_cast<std::uint32_t>(hal::kFaultCommTimeout));
  EXPECT_EQ(base.status().faults, static_cast<std::uint32_t>(hal::kFaultCommTimeout));
  EXPECT_EQ(sim.arm_command().norm(), 0.0);
  EXPECT_EQ(sim.wheel_command().norm(), 0.0);
  EXPECT_EQ(arm.write_velocity({0.1, 0, 0, 0, 0}), hal::IoResult::fault);  // latched
  ASSERT_EQ(arm.reset_faults(), hal::IoResult::ok);
  EXPECT_EQ(arm.write_velocity({0.1, 0, 0, 0, 0}), hal::IoResult::ok);
  EXPECT_EQ(arm.read(af), hal::IoResult::ok);

  // Off by default: 10 s without a write is no fault.
  Simulator quiet(youbot_model());
  LockstepClock quiet_clock(quiet);
  SimArm quiet_arm(quiet);
  ASSERT_EQ(quiet_arm.enable(true), hal::IoResult::ok);
  quiet_clock.sleep_until_ns(10'000 * kMs);
  EXPECT_EQ(quiet_arm.read(af), hal::IoResult::ok);
}

// ---------------------------------------------------------------------------------------------
// Determinism

// Everything a run produced, as raw bits.
struct Trace {
  std::vector<std::uint64_t> bits;
  void add(double x) { bits.push_back(std::bit_cast<std::uint64_t>(x)); }
};

Trace closed_loop_run() {
  SimConfig cfg;  // lag, limits, noise, quantization all on
  cfg.quantize_encoders = true;
  cfg.arm_position_noise_std = 1e-4;
  cfg.odometry_position_noise_std = 1e-3;
  cfg.odometry_heading_noise_std = 1e-3;
  cfg.scanner.range_noise_std = 0.01;
  cfg.wrist.range_noise_std = 0.002;
  cfg.seed = 7;
  cfg.initial_q = test::forward_pose();
  Simulator sim(youbot_model(), cfg);
  (void)sim.scene().set_cube({{0.9, 0.0, 0.25}, 0.1, 0.3});
  (void)sim.scene().add_cylinder({1.5, 1.0, 0.2, kInfiniteHeight});
  (void)sim.scene().add_point_obstacle({-1.0, 0.5});
  LockstepClock clock(sim, 1 * kMs);
  SimArm arm(sim);
  SimBase base(sim);
  SimBaseScanner scanner(sim);
  SimWristDepth wrist(sim);
  (void)arm.enable(true);
  (void)base.enable(true);
  Rng commands(99);
  auto reading = std::make_unique<hal::RangeReading>();
  Trace trace;
  hal::ArmFeedback af;
  hal::BaseFeedback bf;
  for (int cycle = 0; cycle < 1500; ++cycle) {  // 6 s at 4 ms
    (void)arm.read(af);
    (void)base.read(bf);
    for (double x : af.position) {
      trace.add(x);
    }
    trace.add(bf.x);
    trace.add(bf.theta);
    trace.add(bf.wheel_angle[2]);
    if (scanner.read(*reading) == hal::IoResult::ok) {
      for (int i = 0; i < reading->count; ++i) {
        trace.add(reading->rays[static_cast<std::size_t>(i)].range);
      }
    }
    if (wrist.read(*reading) == hal::IoResult::ok) {
      for (int i = 0; i < reading->count; ++i) {
        trace.add(reading->rays[static_cast<std::size_t>(i)].range);
      }
    }
    std::array<double, 5> qd{};
    for (double& v : qd) {
      v = 0.6 * (commands.uniform01() - 0.5);
    }
    (void)arm.write_velocity(qd);
    (void)base.write_twist(0.2 * (commands.uniform01() - 0.5), 0.1,
                           0.3 * (commands.uniform01() - 0.5));
    clock.sleep_until_ns(clock.now_ns() + 4 * kMs);
  }
  return trace;
}

TEST(SimDeterminism, TwoRunsAreIdenticalBitForBit) {
  const Trace a = closed_loop_run();
  const Trace b = closed_loop_run();
  ASSERT_GT(a.bits.size(), 20000u);
  EXPECT_TRUE(a.bits == b.bits);
}

}  // namespace
}  // namespace orbit::sim
