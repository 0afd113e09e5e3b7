// The emulated robot's true pose from the drive emulator's motors (EmulatedRobotPose*), and the
// emulated range sensors of orbit-drive-emu on the wire (OrbitDriveEmuSensors*): the laser over
// SCIP 2.0 on a pty read with the real driver (hal::scip::ScipDevice), the wrist depth as
// orbit-depthd's datagrams read with hal::DepthSocketReceiver, both against references computed
// here from the scenario. Deadlines only stop a hung test; nothing asserts how fast it runs.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "orbit/control/arm_kinematics.hpp"
#include "orbit/fw/config.hpp"
#include "orbit/fw/scenario.hpp"
#include "orbit/fw/sim_setup.hpp"
#include "orbit/hal/can/tmcl.hpp"
#include "orbit/hal/depth/depth_socket.hpp"
#include "orbit/hal/scip/scip_device.hpp"
#include "orbit/sim/emulated_robot_pose.hpp"
#include "orbit/sim/ray_cast.hpp"
#include "orbit/sim/scene.hpp"
#include "orbit/sim/tmcl_emulator.hpp"
#include "orbit/sim/tmcl_emulator_cli.hpp"

#ifndef ORBIT_DRIVE_EMU
#error "ORBIT_DRIVE_EMU must be the path of orbit-drive-emu"
#endif
#ifndef ORBIT_SOURCE_DIR
#error "ORBIT_SOURCE_DIR must be the source tree"
#endif

namespace {

using namespace orbit;

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr std::int64_t kMs = 1'000'000;

// ---------------------------------------------------------------------------------------------
// EmulatedRobotPose against closed forms.

// youBot base (facts §2), typed here rather than loaded: the reference must not share the code.
constexpr double kR = 0.0475;
constexpr double kLx = 0.2355;
constexpr double kLy = 0.15;
constexpr double kWheelGear = 364.0 / 9405.0;

TEST(EmulatedRobotPose, BaseAtConstantWheelRpmFollowsTheClosedFormArc) {
  sim::TmclEmulator emu(sim::EmulatorConfig::two_buses(), 0);
  const double vx = 0.2, vy = -0.1, wz = 0.4;  // m/s, m/s, rad/s
  const double k = (kLx + kLy) / kR;
  // Inverse mecanum map (youbot_driver's), wheels LF RF LB RB, rad/s -> motor rpm.
  const double w[4] = {(-vx + vy) / kR + k * wz, (vx + vy) / kR + k * wz, (-vx - vy) / kR + k * wz,
                       (vx - vy) / kR + k * wz};
  for (int i = 0; i < 4; ++i) {
    sim::EmulatedMotor& m = emu.motor(static_cast<std::uint8_t>(1 + i));
    m.set_acceleration(1'000'000);  // ramp over in ~2 ms
    m.command_velocity(w[i] / (kWheelGear * kTwoPi) * 60.0);
  }
  const std::int64_t t0 = 20 * kMs;  // constant speed from here on
  emu.advance_to(t0);
  const control::MecanumModel mecanum{kR, kLx, kLy};
  const control::BasePose start{0.5, -0.2, 0.3};
  sim::EmulatedRobotPose pose(emu, mecanum, 0.084, start, control::ArmVector::Zero());
  constexpr std::int64_t kStep = 2 * kMs;
  for (std::int64_t t = t0 + kStep; t <= t0 + 1000 * kMs; t += kStep) {
    pose.step(t);
  }
  const double T = 1.0;
  // Constant body twist: theta = theta0 + wz t; the world velocity R(theta) (vx, vy) integrates to
  // x = x0 + (vx (sin th1 - sin th0) + vy (cos th1 - cos th0)) / wz, and y likewise.
  const double th0 = start.theta, th1 = start.theta + wz * T;
  const double x =
      start.x + (vx * (std::sin(th1) - std::sin(th0)) + vy * (std::cos(th1) - std::cos(th0))) / wz;
  const double y =
      start.y + (-vx * (std::cos(th1) - std::cos(th0)) + vy * (std::sin(th1) - std::sin(th0))) / wz;
  // Mid-step heading: per step the chord is taken as v dt instead of v dt sinc(wz dt / 2), a
  // relative error of (wz dt)^2 / 24 = 2.7e-8: 6e-9 m over the 0.22 m travelled. 1e-7 m bounds it
  // with room for rounding; the heading is exact up to rounding.
  EXPECT_NEAR(pose.base().theta, th1, 1e-9);
  EXPECT_NEAR(pose.base().x, x, 1e-7);
  EXPECT_NEAR(pose.base().y, y, 1e-7);
  EXPECT_EQ(pose.steps(), 500u);
  const Eigen::Isometry3d T_w_b = pose.base_in_world();
  EXPECT_NEAR(T_w_b.translation().z(), 0.084, 1e-12);
  EXPECT_NEAR(std::atan2(T_w_b.linear()(1, 0), T_w_b.linear()(0, 0)), std::remainder(th1, kTwoPi),
              1e-9);
}

TEST(EmulatedRobotPose, CoarseStepsAreVisiblyWorseSoTheToleranceMeansSomething) {
  sim::TmclEmulator emu(sim::EmulatorConfig::two_buses(), 0);
  const double k = (kLx + kLy) / kR;
  const double wz = 1.0, vx = 0.3;
  const double w[4] = {-vx / kR + k * wz, vx / kR + k * wz, -vx / kR + k * wz, vx / kR + k * wz};
  for (int i = 0; i < 4; ++i) {
    sim::EmulatedMotor& m = emu.motor(static_cast<std::uint8_t>(1 + i));
    m.set_acceleration(1'000'000);
    m.command_velocity(w[i] / (kWheelGear * kTwoPi) * 60.0);
  }
  emu.advance_to(20 * kMs);
  sim::EmulatedRobotPose pose(emu, {kR, kLx, kLy}, 0.084, {}, control::ArmVector::Zero());
  pose.step(20 * kMs + 1000 * kMs);  // one 1 s step: chord error (wz T)^2 / 24 = 4 %
  const double x = vx * std::sin(1.0) / wz;
  EXPECT_GT(std::abs(pose.base().x - x), 1e-3);
}

TEST(EmulatedRobotPose, ArmAnglesFromTrueTicksWhateverTheEncoderOffsets) {
  // youbot-manipulator.cfg gears and inversions, typed here.
  const double gear[5] = {1.0 / 156, 1.0 / 156, 1.0 / 100, 1.0 / 71, 1.0 / 71};
  const double sign[5] = {-1, -1, +1, -1, -1};
  const std::array<double, 5> q0{{2.5, 1.2, -2.0, 1.5, 2.0}};
  for (const bool calibrated : {true, false}) {
    sim::EmulatorConfig cfg = sim::EmulatorConfig::two_buses();
    cfg.q = q0;
    cfg.calibrated = calibrated;
    sim::TmclEmulator emu(cfg, 0);
    sim::EmulatedRobotPose pose(emu, {kR, kLx, kLy}, 0.084, {}, control::ArmVector::Zero());
    for (int j = 0; j < 5; ++j) {
      const double half_tick = 0.5 / 4000.0 * gear[j] * kTwoPi;
      EXPECT_NEAR(pose.q()[j], q0[static_cast<std::size_t>(j)], half_tick + 1e-12)
          << "joint " << j + 1 << " calibrated " << calibrated;
    }
    // Move joint 3 (module 7) for 0.3 s, then compare with the tick formula.
    emu.motor(7).command_velocity(-300.0);
    pose.step(300 * kMs);
    for (int j = 0; j < 5; ++j) {
      const double ticks = emu.motor(static_cast<std::uint8_t>(5 + j)).true_ticks();
      EXPECT_NEAR(pose.q()[j], sign[j] * ticks / 4000.0 * gear[j] * kTwoPi, 1e-12);
    }
    EXPECT_LT(pose.q()[2], q0[2] - 0.05);  // it did move (-300 rpm at 1/100: ~0.08 rad)
  }
}

TEST(EmulatedRobotPose, WithoutModulesTheConfiguredPoseStays) {
  sim::TmclEmulator emu(sim::EmulatorConfig::base_only(), 0);
  control::ArmVector q;
  q << 1, 2, -1, 1.5, 2;
  sim::EmulatedRobotPose pose(emu, {kR, kLx, kLy}, 0.084, {1.0, 2.0, 0.5}, q);
  pose.step(500 * kMs);
  EXPECT_EQ(pose.q(), q);
  EXPECT_DOUBLE_EQ(pose.base().x, 1.0);
  EXPECT_DOUBLE_EQ(pose.base().y, 2.0);
  EXPECT_DOUBLE_EQ(pose.base().theta, 0.5);
}

// ---------------------------------------------------------------------------------------------
// orbit-drive-emu with --scip-link and --depth-socket.

constexpr int kDeadlineMs = 10'000;

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

struct Child {
  pid_t pid = -1;
  int out = -1;
};

Child spawn(const std::vector<std::string>& args, const std::vector<int>& inherit) {
  int out[2];
  EXPECT_EQ(pipe2(out, O_CLOEXEC), 0);
  std::vector<std::string> argv_s{ORBIT_DRIVE_EMU};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) {
    argv.push_back(a.data());
  }
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out[1], 1);
    for (const int fd : inherit) {
      fcntl(fd, F_SETFD, 0);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(out[1]);
  return {pid, out[0]};
}

std::string read_until(int fd, const std::string& needle) {
  std::string s;
  char buf[512];
  while (s.find(needle) == std::string::npos) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, kDeadlineMs) <= 0) {
      break;
    }
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n <= 0) {
      break;
    }
    s.append(buf, static_cast<std::size_t>(n));
  }
  return s;
}

int stop(const Child& c, std::string* out) {
  kill(c.pid, SIGTERM);
  *out = read_until(c.out, "\nnever\n");  // to EOF
  int status = 0;
  waitpid(c.pid, &status, 0);
  close(c.out);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// The emulator on two idle socketpair buses, the scenario's scene and pose.
class OrbitDriveEmuSensors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = "/tmp/orbit-emusens-" + std::to_string(getpid()) + "-" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    link_ = dir_ + ".scip";
    sock_ = dir_ + ".depth";
    cfg_ = fw::load_config(ORBIT_SOURCE_DIR "/config/orbitd.yaml");
    model_ = fw::robot_model_from_config(cfg_);
    sc_ = fw::load_scenario(ORBIT_SOURCE_DIR "/config/scenarios/estimated_pivot.yaml");
    ASSERT_EQ(scene_.set_cube({sc_.cube_center, sc_.cube_edge, sc_.cube_yaw}),
              sim::SceneResult::ok);
    for (const auto& c : sc_.cylinders) {
      ASSERT_EQ(scene_.add_cylinder({c.x, c.y, c.radius, c.height}), sim::SceneResult::ok);
    }
    for (const auto& p : sc_.points) {
      ASSERT_EQ(scene_.add_point_obstacle({p.x, p.y}), sim::SceneResult::ok);
    }
    T_w_b_.translation() = Eigen::Vector3d(sc_.base.x, sc_.base.y, model_.base_link_height);
    T_w_b_.linear() =
        Eigen::AngleAxisd(sc_.base.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    ASSERT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, arm_), 0);
    ASSERT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, base_), 0);
  }
  void TearDown() override {
    for (const int fd : {arm_[0], arm_[1], base_[0], base_[1]}) {
      close(fd);
    }
  }
  Child start(const std::vector<std::string>& extra) {
    std::string q;
    for (int j = 0; j < 5; ++j) {
      q += (j > 0 ? "," : "") + std::to_string(sc_.q[j]);
    }
    std::vector<std::string> args{
        "--arm-fd",   std::to_string(arm_[1]),
        "--base-fd",  std::to_string(base_[1]),
        "--q",        q,
        "--scenario", ORBIT_SOURCE_DIR "/config/scenarios/estimated_pivot.yaml",
        "--config",   ORBIT_SOURCE_DIR "/config/orbitd.yaml",
        "--stats"};
    args.insert(args.end(), extra.begin(), extra.end());
    Child c = spawn(args, {arm_[1], base_[1]});
    const std::string banner = read_until(c.out, "ready\n");
    EXPECT_NE(banner.find("orbit-drive-emu: ready"), std::string::npos) << banner;
    return c;
  }

  std::string dir_, link_, sock_;
  fw::OrbitdConfig cfg_;
  control::RobotModel model_;
  fw::Scenario sc_;
  sim::Scene scene_;
  Eigen::Isometry3d T_w_b_ = Eigen::Isometry3d::Identity();
  int arm_[2] = {-1, -1};
  int base_[2] = {-1, -1};
};

TEST_F(OrbitDriveEmuSensors, LaserScanOverScipMatchesARayCastFromTheLaserPose) {
  const Child c = start({"--scip-link", link_});
  hal::scip::ScipDevice dev;
  const hal::scip::OpenResult r = dev.open(link_.c_str());
  ASSERT_TRUE(r.ok) << r.message.data();
  // Two scans: the second is a full revolution after the driver's start-up.
  int scans = 0;
  const std::int64_t deadline = now_ns() + 10'000 * kMs;
  const std::int64_t t_first = now_ns();
  std::int64_t t_last = t_first;
  while (scans < 6 && now_ns() < deadline) {
    if (dev.poll(deadline) == hal::scip::PollResult::kScan) {
      ++scans;
      t_last = now_ns();
    }
  }
  ASSERT_EQ(scans, 6);
  std::printf("laser: 6 scans in %.3f s after open\n",
              1e-9 * static_cast<double>(t_last - t_first));
  const hal::RangeReading& reading = dev.reading();
  ASSERT_GT(reading.count, 600);
  const Eigen::Isometry3d T_w_l = T_w_b_ * model_.base_to_laser;
  int hits = 0, cube_hits = 0, cylinder_hits = 0;
  for (int i = 0; i < reading.count; ++i) {
    const hal::RangeRay& ray = reading.rays[static_cast<std::size_t>(i)];
    sim::Ray world;
    world.origin = T_w_l.translation();
    world.direction =
        T_w_l.linear() * Eigen::Vector3d(std::cos(ray.azimuth), std::sin(ray.azimuth), 0.0);
    const sim::RayHit hit = sim::cast_ray(scene_, world, 5.6);
    const bool expect_valid = hit.kind != sim::HitKind::none && hit.distance >= 0.02;
    ASSERT_EQ(ray.valid, expect_valid) << "ray " << i << " azimuth " << ray.azimuth;
    if (expect_valid) {
      ++hits;
      cube_hits += hit.kind == sim::HitKind::cube ? 1 : 0;
      cylinder_hits += hit.kind == sim::HitKind::cylinder ? 1 : 0;
      EXPECT_NEAR(ray.range, hit.distance, 0.01 + 0.0005) << "ray " << i;
    }
  }
  EXPECT_GT(cube_hits, 20);      // the cube's front face, 1 m ahead
  EXPECT_GT(cylinder_hits, 10);  // the cylinder on the left
  EXPECT_EQ(hits, cube_hits + cylinder_hits);
  dev.close();
  std::string out;
  EXPECT_EQ(stop(c, &out), 0);
  EXPECT_NE(out.find("laser commands"), std::string::npos) << out;
  std::printf("%s", out.substr(out.find("pose steps")).c_str());
}

// One TMCL request on a bus fd, its reply's value (the emulator answers each request).
bool exchange(int fd, std::uint8_t module, hal::tmcl::Command command, std::uint8_t type,
              std::int32_t value, std::int32_t* reply_value) {
  hal::tmcl::Request rq;
  rq.can_id = module;
  rq.command = static_cast<std::uint8_t>(command);
  rq.type = type;
  rq.value = value;
  const can_frame f = hal::tmcl::encode_request(rq);
  if (write(fd, &f, sizeof f) != static_cast<ssize_t>(sizeof f)) {
    return false;
  }
  pollfd p{fd, POLLIN, 0};
  can_frame r{};
  if (poll(&p, 1, kDeadlineMs) <= 0 || read(fd, &r, sizeof r) != static_cast<ssize_t>(sizeof r)) {
    return false;
  }
  hal::tmcl::Reply reply;
  if (hal::tmcl::decode_reply(r, reply) != hal::tmcl::DecodeError::none || reply.status != 100) {
    return false;
  }
  *reply_value = reply.value;
  return true;
}

TEST_F(OrbitDriveEmuSensors, LaserFollowsTheBaseDrivenOverCan) {
  const Child c = start({"--scip-link", link_});
  // Drive forward at 0.1 m/s for ~1 s with ROR on the base bus, stop, read the wheel encoders.
  const double w = 0.1 / kR;  // rad/s
  const auto rpm = static_cast<std::int32_t>(std::lround(w / (kWheelGear * kTwoPi) * 60.0));
  const std::int32_t wheel_rpm[4] = {-rpm, rpm, -rpm, rpm};  // LF RF LB RB: pure vx
  std::int32_t v = 0;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(exchange(base_[0], static_cast<std::uint8_t>(1 + i),
                         hal::tmcl::Command::rotate_right, 0, wheel_rpm[i], &v));
  }
  usleep(1'000'000);
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(exchange(base_[0], static_cast<std::uint8_t>(1 + i), hal::tmcl::Command::motor_stop,
                         0, 0, &v));
  }
  usleep(600'000);  // the ramp down (2000 rpm/s) is over
  double a[4];
  for (int i = 0; i < 4; ++i) {
    std::int32_t ticks = 0;
    ASSERT_TRUE(exchange(base_[0], static_cast<std::uint8_t>(1 + i),
                         hal::tmcl::Command::get_axis_parameter, 1, 0, &ticks));
    a[i] = ticks / 4000.0 * kWheelGear * kTwoPi;  // wheels start at 0 ticks
  }
  // Forward mecanum map, typed here (any time profile: the wheels stayed proportional).
  const double dx = kR / 4 * (-a[0] + a[1] - a[2] + a[3]);
  const double dy = kR / 4 * (a[0] + a[1] - a[2] - a[3]);
  const double dth = kR / (4 * (kLx + kLy)) * (a[0] + a[1] + a[2] + a[3]);
  ASSERT_GT(dx, 0.05);  // it moved: the unmoved scan would be >= 5 cm off on the cube
  EXPECT_NEAR(dy, 0.0, 1e-4);
  EXPECT_NEAR(dth, 0.0, 1e-3);
  Eigen::Isometry3d T_w_b = T_w_b_;
  T_w_b.translation() += T_w_b_.linear() * Eigen::Vector3d(dx, dy, 0.0);
  T_w_b.linear() =
      T_w_b.linear() * Eigen::AngleAxisd(dth, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Isometry3d T_w_l = T_w_b * model_.base_to_laser;

  hal::scip::ScipDevice dev;
  const hal::scip::OpenResult r = dev.open(link_.c_str());
  ASSERT_TRUE(r.ok) << r.message.data();
  int scans = 0;
  const std::int64_t deadline = now_ns() + 10'000 * kMs;
  while (scans < 3 && now_ns() < deadline) {
    scans += dev.poll(deadline) == hal::scip::PollResult::kScan ? 1 : 0;
  }
  ASSERT_EQ(scans, 3);
  const hal::RangeReading& reading = dev.reading();
  int cube_hits = 0, mismatched = 0;
  for (int i = 0; i < reading.count; ++i) {
    const hal::RangeRay& ray = reading.rays[static_cast<std::size_t>(i)];
    sim::Ray world;
    world.origin = T_w_l.translation();
    world.direction =
        T_w_l.linear() * Eigen::Vector3d(std::cos(ray.azimuth), std::sin(ray.azimuth), 0.0);
    const sim::RayHit hit = sim::cast_ray(scene_, world, 5.6);
    const bool expect_valid = hit.kind != sim::HitKind::none && hit.distance >= 0.02;
    if (ray.valid != expect_valid) {
      ++mismatched;  // a ray grazing an edge, within the reference's tick rounding
      continue;
    }
    if (expect_valid && hit.kind == sim::HitKind::cube) {
      ++cube_hits;
      EXPECT_NEAR(ray.range, hit.distance, 0.01 + 0.0005) << "ray " << i;
    }
  }
  EXPECT_LE(mismatched, 2);
  EXPECT_GT(cube_hits, 20);
  dev.close();
  std::string out;
  EXPECT_EQ(stop(c, &out), 0);
  std::printf("moved dx %.4f m; %s", dx, out.substr(out.find("pose steps")).c_str());
}

TEST_F(OrbitDriveEmuSensors, ScipFaultOptionsReachTheWire) {
  const Child c =
      start({"--scip-link", link_, "--scip-checksum-every", "60", "--scip-stall-at", "0.0",
             "--scip-stall-for", "0.3", "--scip-unplug-at", "1.2", "--scip-replug-after", "0.3"});
  hal::scip::ScipDevice dev;
  hal::scip::OpenResult r = dev.open(link_.c_str());
  ASSERT_TRUE(r.ok) << r.message.data();
  // Stream until the unplug, then open again until the replugged pty answers, one more scan.
  bool unplugged = false;
  std::int64_t deadline = now_ns() + 10'000 * kMs;
  while (!unplugged && now_ns() < deadline) {
    unplugged = dev.poll(deadline) == hal::scip::PollResult::kUnplugged;
  }
  ASSERT_TRUE(unplugged);
  std::uint64_t parser_errors = 0;
  for (const std::uint64_t n : dev.counters().parser_errors) {
    parser_errors += n;
  }
  EXPECT_GT(parser_errors, 0u);  // every 60th data line (one scan in ~3) has a wrong checksum
  deadline = now_ns() + 10'000 * kMs;
  do {
    usleep(50'000);
    r = dev.open(link_.c_str());
  } while (!r.ok && now_ns() < deadline);
  ASSERT_TRUE(r.ok) << r.message.data();
  hal::scip::PollResult last = hal::scip::PollResult::kNotOpen;
  while (last != hal::scip::PollResult::kScan && now_ns() < deadline) {
    last = dev.poll(deadline);
  }
  dev.close();
  std::string out;
  EXPECT_EQ(stop(c, &out), 0);
  EXPECT_EQ(last, hal::scip::PollResult::kScan) << static_cast<int>(last) << "\n" << out;
  EXPECT_NE(out.find("unplugs 1 replugs 1"), std::string::npos) << out;
  EXPECT_EQ(out.find("checksum_faults 0 "), std::string::npos) << out;
  EXPECT_EQ(out.find("stalled 0 "), std::string::npos) << out;
}

TEST_F(OrbitDriveEmuSensors, WristDepthPacketsSeeTheCubeFaceOnTheOpticalAxis) {
  hal::DepthSocketReceiver rx(sock_);
  const std::int64_t t_spawn = now_ns();
  const Child c = start({"--depth-socket", sock_});
  // Reference: the camera ray against the cube's faces (slab method, axis-aligned cube: yaw 0 in
  // this scenario).
  ASSERT_EQ(sc_.cube_yaw, 0.0);
  control::ArmWorkspace ws;
  control::arm_forward_kinematics(model_.arm, sc_.q, ws);
  const Eigen::Isometry3d T_w_e = T_w_b_ * ws.camera;
  const Eigen::Vector3d o = T_w_e.translation();
  const Eigen::Vector3d d = T_w_e.linear().col(0);
  double t_in = -1e9, t_out = 1e9;
  for (int a = 0; a < 3; ++a) {
    const double lo = sc_.cube_center[a] - 0.5 * sc_.cube_edge;
    const double hi = sc_.cube_center[a] + 0.5 * sc_.cube_edge;
    ASSERT_GT(std::abs(d[a]), 1e-9);
    double t1 = (lo - o[a]) / d[a], t2 = (hi - o[a]) / d[a];
    t_in = std::max(t_in, std::min(t1, t2));
    t_out = std::min(t_out, std::max(t1, t2));
  }
  ASSERT_LT(t_in, t_out) << "the camera axis misses the cube";
  ASSERT_GT(t_in, 0.0);
  const Eigen::Vector3d expected_e(t_in, 0.0, 0.0);  // on the optical axis, at the face

  std::vector<std::int64_t> stamps;
  std::uint32_t last_seq = 0;
  const std::int64_t deadline = now_ns() + 10'000 * kMs;
  while (stamps.size() < 31 && now_ns() < deadline) {
    hal::ObjectPointReading reading;
    if (rx.read(reading) != hal::IoResult::ok) {
      usleep(2000);
      continue;
    }
    const std::int64_t t_rx = now_ns();
    EXPECT_GE(reading.stamp_ns, t_spawn);
    EXPECT_LE(reading.stamp_ns, t_rx);
    if (!stamps.empty()) {
      EXPECT_GT(reading.sequence, last_seq);
    }
    last_seq = reading.sequence;
    stamps.push_back(reading.stamp_ns);
    const control::DepthMeasurement& m = reading.measurement;
    ASSERT_TRUE(m.confident);
    EXPECT_LT((m.p_e - expected_e).norm(), 0.01)
        << "p_e " << m.p_e.transpose() << " expected " << expected_e.transpose();
  }
  ASSERT_EQ(stamps.size(), 31u);
  const double span = 1e-9 * static_cast<double>(stamps.back() - stamps.front());
  std::printf("depth: 30 intervals in %.3f s of stamps: %.1f Hz; face at %.4f m\n", span,
              30.0 / span, t_in);
  std::string out;
  EXPECT_EQ(stop(c, &out), 0);
  EXPECT_NE(out.find("depth frames"), std::string::npos) << out;
  std::printf("%s", out.substr(out.find("pose steps")).c_str());
}

TEST_F(OrbitDriveEmuSensors, DepthStopAtEndsThePackets) {
  hal::DepthSocketReceiver rx(sock_);
  const Child c = start({"--depth-socket", sock_, "--depth-stop-at", "0.3"});
  // Packets come, then none: after the stop the receiver stays stale for good.
  int ok = 0;
  int stale_after_ok = 0;
  const std::int64_t deadline = now_ns() + 10'000 * kMs;
  while (now_ns() < deadline && stale_after_ok < 500) {
    hal::ObjectPointReading reading;
    if (rx.read(reading) == hal::IoResult::ok) {
      ++ok;
      stale_after_ok = 0;
    } else if (ok > 0) {
      ++stale_after_ok;
    }
    usleep(2000);
  }
  EXPECT_GE(ok, 1);
  EXPECT_EQ(stale_after_ok, 500);  // >= 1 s without a packet
  std::string out;
  EXPECT_EQ(stop(c, &out), 0);
  EXPECT_NE(out.find("stopped 1"), std::string::npos) << out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The sensor options of the command line.

namespace {

orbit::sim::EmulatorCliResult parse(std::vector<std::string> args) {
  args.insert(args.begin(), {"orbit-drive-emu", "--base-fd", "3"});
  return orbit::sim::parse_emulator_args(args);
}

TEST(EmuCliSensors, ParsesEverySensorOption) {
  const auto r = parse({"--scenario",
                        "s.yaml",
                        "--config",
                        "c.yaml",
                        "--scip-link",
                        "/tmp/l",
                        "--depth-socket",
                        "/tmp/d",
                        "--scip-checksum-every",
                        "5",
                        "--scip-truncate-every=7",
                        "--scip-stall-at",
                        "1.5",
                        "--scip-stall-for",
                        "0.5",
                        "--scip-unplug-at",
                        "3",
                        "--scip-replug-after",
                        "2",
                        "--depth-stop-at",
                        "4"});
  ASSERT_TRUE(r.ok) << r.error;
  const auto& s = r.options.sensors;
  EXPECT_EQ(s.scenario_path, "s.yaml");
  EXPECT_EQ(s.config_path, "c.yaml");
  EXPECT_EQ(s.scip_link, "/tmp/l");
  EXPECT_EQ(s.depth_socket, "/tmp/d");
  EXPECT_EQ(s.scip_checksum_every, 5u);
  EXPECT_EQ(s.scip_truncate_every, 7u);
  EXPECT_DOUBLE_EQ(s.scip_stall_at, 1.5);
  EXPECT_DOUBLE_EQ(s.scip_stall_for, 0.5);
  EXPECT_DOUBLE_EQ(s.scip_unplug_at, 3.0);
  EXPECT_DOUBLE_EQ(s.scip_replug_after, 2.0);
  EXPECT_DOUBLE_EQ(s.depth_stop_at, 4.0);
  EXPECT_TRUE(s.any());
  const auto none = parse({});
  ASSERT_TRUE(none.ok) << none.error;
  EXPECT_FALSE(none.options.sensors.any());
  EXPECT_LT(none.options.sensors.scip_unplug_at, 0.0);
}

TEST(EmuCliSensors, RejectsInconsistentSensorOptions) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--scip-link", "/tmp/l"}, "needs --scenario"},
      {{"--depth-socket", "/tmp/d"}, "needs --scenario"},
      {{"--scenario", "s", "--scip-checksum-every", "3"}, "need --scip-link"},
      {{"--scenario", "s", "--scip-link", "l", "--scip-checksum-every", "0"}, "count"},
      {{"--scenario", "s", "--scip-link", "l", "--scip-stall-at", "1"}, "go together"},
      {{"--scenario", "s", "--scip-link", "l", "--scip-replug-after", "1"},
       "needs --scip-unplug-at"},
      {{"--scenario", "s", "--scip-link", "l", "--depth-stop-at", "1"}, "needs --depth-socket"},
      {{"--scenario", "s", "--depth-socket", "d", "--depth-stop-at", "-1"}, "seconds"},
      {{"--scenario", "s", "--scip-link", "p", "--depth-socket", "p"}, "same path"},
      {{"--scenario", "s", "--scenario", "t"}, "given twice"},
      {{"--scip-link", ""}, "empty path"},
  };
  for (const auto& [args, what] : cases) {
    const auto r = parse(args);
    EXPECT_FALSE(r.ok) << args[0];
    EXPECT_NE(r.error.find(what), std::string::npos) << r.error << " (wanted: " << what << ")";
  }
}

}  // namespace
