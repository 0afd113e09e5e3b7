// systemd notification: the datagrams SystemdNotifier sends arrive on the socket NOTIFY_SOCKET
// names (a path and an abstract name), the watchdog interval is half of WATCHDOG_USEC, and the
// gate pings only while the RT heartbeat advances and the loop is not overrunning. A real-clock
// run then notifies READY=1 first, WATCHDOG=1 while it runs and STOPPING=1 at the end.
#include <gtest/gtest.h>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "orbit/fw/config.hpp"
#include "orbit/fw/realtime.hpp"
#include "orbit/fw/realtime_run.hpp"
#include "orbit/fw/scenario.hpp"
#include "orbit/fw/sd_notify.hpp"
#include "orbit/fw/sim_setup.hpp"
#include "orbit/fw/watchdog_gate.hpp"

namespace orbit::fw {
namespace {

// A datagram socket standing in for systemd's notify socket.
class NotifySocket {
 public:
  explicit NotifySocket(const std::string& name) : name_(name) {
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::memcpy(addr.sun_path, name.data(), name.size());
    socklen_t len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name.size());
    if (name[0] == '@') {
      addr.sun_path[0] = '\0';
    } else {
      unlink(name.c_str());
      len += 1;
    }
    bound_ = bind(fd_, reinterpret_cast<const sockaddr*>(&addr), len) == 0;
    timeval tv{0, 50'000};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  }
  ~NotifySocket() {
    close(fd_);
    if (name_[0] != '@') {
      unlink(name_.c_str());
    }
  }
  bool bound() const { return bound_; }
  std::vector<std::string> receive_all() {
    std::vector<std::string> out;
    char buf[512];
    for (;;) {
      const ssize_t n = recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) {
        return out;
      }
      out.emplace_back(buf, static_cast<std::size_t>(n));
    }
  }

 private:
  std::string name_;
  int fd_ = -1;
  bool bound_ = false;
};

TEST(SystemdNotify, DatagramsReachAPathAndAnAbstractSocket) {
  for (const std::string& name : {testing::TempDir() + "orbit-notify.sock",
                                  std::string("@orbit-notify-test-") + std::to_string(getpid())}) {
    NotifySocket sock(name);
    ASSERT_TRUE(sock.bound()) << name;
    setenv("NOTIFY_SOCKET", name.c_str(), 1);
    setenv("WATCHDOG_USEC", "400000", 1);
    unsetenv("WATCHDOG_PID");
    SystemdNotifier notifier;
    EXPECT_TRUE(notifier.active());
    EXPECT_EQ(notifier.watchdog_interval_ns(), 200'000'000);
    EXPECT_TRUE(notifier.notify("READY=1"));
    EXPECT_TRUE(notifier.notify("WATCHDOG=1"));
    EXPECT_EQ(sock.receive_all(), (std::vector<std::string>{"READY=1", "WATCHDOG=1"})) << name;
  }
  unsetenv("NOTIFY_SOCKET");
  unsetenv("WATCHDOG_USEC");
}

TEST(SystemdNotify, WithoutNotifySocketNothingIsSent) {
  unsetenv("NOTIFY_SOCKET");
  SystemdNotifier notifier;
  EXPECT_FALSE(notifier.active());
  EXPECT_EQ(notifier.watchdog_interval_ns(), 0);
  EXPECT_TRUE(notifier.notify("READY=1"));  // a no-op, not an error
}

TEST(SystemdNotify, WatchdogMeantForAnotherProcessIsIgnored) {
  const std::string name = std::string("@orbit-notify-pid-") + std::to_string(getpid());
  NotifySocket sock(name);
  setenv("NOTIFY_SOCKET", name.c_str(), 1);
  setenv("WATCHDOG_USEC", "400000", 1);
  setenv("WATCHDOG_PID", std::to_string(getpid() + 1).c_str(), 1);
  SystemdNotifier notifier;
  EXPECT_EQ(notifier.watchdog_interval_ns(), 0);
  unsetenv("NOTIFY_SOCKET");
  unsetenv("WATCHDOG_USEC");
  unsetenv("WATCHDOG_PID");
}

TEST(WatchdogGate, PingsOnlyWhileTheHeartbeatAdvancesAndOverrunsStayBelowK) {
  WatchdogGate gate(5);
  EXPECT_TRUE(gate.should_ping(10, 0));
  EXPECT_TRUE(gate.should_ping(260, 0));
  EXPECT_FALSE(gate.should_ping(260, 0)) << "a stuck loop";
  EXPECT_TRUE(gate.should_ping(300, 4));
  EXPECT_FALSE(gate.should_ping(310, 5)) << "K overruns in a row";
  EXPECT_TRUE(gate.should_ping(320, 0)) << "recovered";
}

TEST(SystemdNotify, RealClockRunSaysReadyPingsTheWatchdogAndSaysStopping) {
  const std::string dir = ORBIT_SOURCE_DIR;
  const OrbitdConfig cfg = load_config(dir + "/config/orbitd.yaml");
  const control::RobotModel model = robot_model_from_config(cfg);
  const Scenario sc = load_scenario(dir + "/config/scenarios/paper_case1.yaml");
  const std::string name = std::string("@orbit-notify-run-") + std::to_string(getpid());
  NotifySocket sock(name);
  ASSERT_TRUE(sock.bound());
  setenv("NOTIFY_SOCKET", name.c_str(), 1);
  setenv("WATCHDOG_USEC", "200000", 1);  // a ping due every 0.1 s
  unsetenv("WATCHDOG_PID");
  RealtimeRunOptions opt;
  opt.realtime =
      missing_realtime_privileges(read_realtime_privileges(), cfg.loop.rt_priority).empty();
  opt.duration_s = 1.0;
  opt.quiet = true;
  // systemd reads its socket as messages come; so does this reader (a full queue drops them).
  std::vector<std::string> got;
  std::atomic<bool> done{false};
  std::thread reader([&] {
    while (!done.load()) {
      for (std::string& m : sock.receive_all()) {
        got.push_back(std::move(m));
      }
    }
  });
  run_realtime_sim(cfg, model, sc, opt);
  done.store(true);
  reader.join();
  for (std::string& m : sock.receive_all()) {
    got.push_back(std::move(m));
  }
  unsetenv("NOTIFY_SOCKET");
  unsetenv("WATCHDOG_USEC");
  ASSERT_GE(got.size(), 3u);
  EXPECT_EQ(got.front().rfind("READY=1", 0), 0u) << got.front();
  EXPECT_EQ(got.back(), "STOPPING=1");
  int pings = 0;
  for (const std::string& m : got) {
    pings += m == "WATCHDOG=1" ? 1 : 0;
  }
  // About 10 in a 1 s run (plus the braking stop); at least half of them on a loaded machine.
  EXPECT_GE(pings, 5);
  EXPECT_LE(pings, 15);
}

}  // namespace
}  // namespace orbit::fw
