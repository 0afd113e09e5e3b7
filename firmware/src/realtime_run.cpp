#include "orbit/fw/realtime_run.hpp"

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <thread>

#include "orbit/fw/input_thread.hpp"
#include "orbit/fw/mailbox_operator.hpp"
#include "orbit/fw/realtime.hpp"
#include "orbit/fw/rt_loop.hpp"
#include "orbit/fw/scenario_run.hpp"
#include "orbit/fw/sd_notify.hpp"
#include "orbit/fw/telemetry_writer.hpp"
#include "orbit/fw/watchdog_gate.hpp"

namespace orbit::fw {

namespace {

// The scenario's profiles as the operator (without --input): replayed in real time (repeating once
// the scenario's duration is over) and published like a network command would be.
class ScenarioInputThread final : public InputThread {
 public:
  ScenarioInputThread(const Scenario& sc, hal::Clock& clock, CommandMailbox& mailbox)
      : operator_(sc, clock.now_ns()),
        clock_(clock),
        mailbox_(mailbox),
        t0_ns_(clock.now_ns()),
        duration_ns_(static_cast<std::int64_t>(std::llround(sc.duration * 1e9))) {}
  ~ScenarioInputThread() override { stop(); }
  ScenarioInputThread(const ScenarioInputThread&) = delete;
  ScenarioInputThread& operator=(const ScenarioInputThread&) = delete;

  void start() override {
    thread_ = std::thread([this] {
      pthread_setname_np(pthread_self(), "orbitd-input");
      while (!stop_.load(std::memory_order_acquire)) {
        const std::int64_t now = clock_.now_ns();
        const std::int64_t into = duration_ns_ > 0 ? (now - t0_ns_) % duration_ns_ : 0;
        OperatorInput in = operator_.read(t0_ns_ + into);
        in.stamp_ns = now;
        mailbox_.publish(in);
        std::this_thread::sleep_for(kPublishInterval);
      }
    });
  }
  void stop() override {
    stop_.store(true, std::memory_order_release);
    if (thread_.joinable()) {
      thread_.join();
    }
  }

 private:
  // 50 Hz, as a gamepad link would send: well inside the operator timeout.
  static constexpr std::chrono::milliseconds kPublishInterval{20};
  ScenarioOperator operator_;
  hal::Clock& clock_;
  CommandMailbox& mailbox_;
  std::int64_t t0_ns_;
  std::int64_t duration_ns_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
};

enum class RtThreadState : int { starting, running, failed };

// SIGINT and SIGTERM are taken by the main thread with sigtimedwait: blocked here, before any
// thread starts, so every thread inherits the mask and none of them is interrupted by them.
sigset_t stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

timespec to_timespec(std::int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(ns % 1'000'000'000);
  return ts;
}

}  // namespace

RealtimeRunResult run_realtime_sim(const OrbitdConfig& cfg, const control::RobotModel& model,
                                   const Scenario& sc, const RealtimeRunOptions& opt) {
  RealtimeRunResult result;
  result.setup = describe_system();
  result.setup.hal = opt.arm != nullptr ? "can" : "sim";
  result.setup.command_line = opt.command_line;
  result.setup.period_s = sc.period;
  // A live operator (--input) runs until a signal unless a duration is given; the scenario's
  // profiles run for the scenario's duration.
  const double duration = opt.duration_s > 0.0 ? opt.duration_s
                          : opt.make_input     ? 0.0
                                               : sc.duration;
  result.setup.duration_s = duration;

  if (opt.realtime) {
    const std::string missing =
        missing_realtime_privileges(read_realtime_privileges(), cfg.loop.rt_priority);
    if (!missing.empty()) {
      throw RealtimeError("cannot run in real time:\n" + missing +
                          "(--no-rt runs without real-time scheduling, for development only)");
    }
    const std::string locked = lock_process_memory(kHeapPrefaultBytes);
    if (!locked.empty()) {
      throw RealtimeError(locked + " (--no-rt runs without locked memory)");
    }
    result.setup.memory_locked = true;
  }

  CommandMailbox mailbox;
  MailboxOperator operator_source(mailbox);
  LockstepRig rig(cfg, model, sc, &operator_source, SimClock::real_time,
                  ExternalDrives{opt.arm, opt.base, opt.wrist, opt.scanner});
  result.stats = std::make_unique<LoopStats>();
  RtLoopOptions loop_options;
  loop_options.period_ns = rig.period_ns();
  loop_options.stop_after_cycles = duration > 0.0 ? cycle_count(duration, sc.period) : 0;
  RtLoop loop(rig.cycle(), rig.clock(), *result.stats, loop_options);

  if (opt.realtime) {
    const std::string off = keep_off_cpu(cfg.loop.cpu);
    if (!off.empty()) {
      throw RealtimeError(off);
    }
  }
  const sigset_t signals = stop_signals();
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  std::unique_ptr<TelemetryRing> ring;
  std::unique_ptr<TelemetryWriter> telemetry;
  if (!opt.log_path.empty()) {
    ring = std::make_unique<TelemetryRing>();
    rig.cycle().set_telemetry(ring.get());
    telemetry = std::make_unique<TelemetryWriter>(
        *ring, opt.log_path, run_log_context(sc, rig.start_ns()),
        [&rig](const CycleRecord& r) { return rig.obstacle_distance_at(r.state.base); });
    telemetry->start();
  }
  StatusMailbox status;
  std::unique_ptr<InputThread> input;
  if (opt.make_input) {
    rig.cycle().set_status(&status);
    input = opt.make_input(InputContext{rig.clock(), mailbox, status});
  } else {
    input = std::make_unique<ScenarioInputThread>(sc, rig.clock(), mailbox);
  }
  input->start();

  std::atomic<RtThreadState> rt_state{RtThreadState::starting};
  std::string rt_error;
  std::thread rt_thread([&] {
    pthread_setname_np(pthread_self(), "orbitd-rt");  // what top, ps -L and the journal show
    if (opt.realtime) {
      rt_error = make_this_thread_realtime(cfg.loop.rt_priority, cfg.loop.cpu);
      if (!rt_error.empty()) {
        rt_state.store(RtThreadState::failed, std::memory_order_release);
        return;
      }
      prefault_stack(kRtStackPrefaultBytes);
    }
    rt_state.store(RtThreadState::running, std::memory_order_release);
    if (opt.observer != nullptr) {
      opt.observer->loop_starting();
    }
    loop.run();
    if (opt.observer != nullptr) {
      opt.observer->loop_finished();
    }
  });
  while (rt_state.load(std::memory_order_acquire) == RtThreadState::starting) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (rt_state.load() == RtThreadState::failed) {
    rt_thread.join();
    input->stop();
    if (telemetry) {
      telemetry->stop();
    }
    rig.cycle().stop();
    throw RealtimeError(rt_error);
  }
  result.setup.policy = opt.realtime ? "SCHED_FIFO" : "SCHED_OTHER (--no-rt)";
  result.setup.priority = opt.realtime ? cfg.loop.rt_priority : 0;
  result.setup.cpu = opt.realtime ? cfg.loop.cpu : -1;
  result.setup.started_utc = utc_timestamp_now();

  // The service thread: signals, systemd readiness and watchdog. WATCHDOG=1 only while the RT
  // loop's heartbeat advances and it is not overrunning: a hung or starved loop gets the service
  // restarted by systemd (Restart=on-failure) rather than kept alive by a healthy side thread.
  SystemdNotifier notifier;
  notifier.notify("READY=1\nSTATUS=running " +
                  std::string(opt.realtime ? "SCHED_FIFO" : "--no-rt"));
  const std::int64_t watchdog_ns = notifier.watchdog_interval_ns();
  const std::int64_t poll_ns =
      watchdog_ns > 0 ? std::min<std::int64_t>(watchdog_ns, 50'000'000) : 50'000'000;
  WatchdogGate watchdog(cfg.loop.overrun_fault_count);
  auto last_watchdog = std::chrono::steady_clock::now();
  while (!loop.finished()) {
    const timespec wait = to_timespec(poll_ns);
    const int sig = sigtimedwait(&signals, nullptr, &wait);
    if (sig > 0 && !result.stopped_by_signal) {
      result.stopped_by_signal = true;
      result.signal = sig;
      loop.request_stop();
      notifier.notify("STOPPING=1");
      if (!opt.quiet) {
        std::printf("orbitd: %s: stopping\n", sig == SIGINT ? "SIGINT" : "SIGTERM");
        std::fflush(stdout);
      }
    }
    const auto now = std::chrono::steady_clock::now();
    if (watchdog_ns > 0 && now - last_watchdog >= std::chrono::nanoseconds(watchdog_ns)) {
      if (watchdog.should_ping(loop.heartbeat(), loop.overrun_streak())) {
        notifier.notify("WATCHDOG=1");
      }
      last_watchdog = now;
    }
  }
  rt_thread.join();
  if (!result.stopped_by_signal) {
    notifier.notify("STOPPING=1");  // a signal's stop said so already
  }
  input->stop();
  result.input_summary = input->summary();
  rig.cycle().stop();
  if (telemetry) {
    telemetry->stop();
    result.log_rows = telemetry->rows();
    result.telemetry_dropped = ring->dropped();
  }
  result.final_state = rig.cycle().supervisor().state();
  result.fault_causes = rig.cycle().supervisor().fault_causes();
  // The signals stay blocked: one that arrives from now on is moot (the robot is stopped) and
  // must not turn the clean exit that follows into a kill.
  return result;
}

}  // namespace orbit::fw
