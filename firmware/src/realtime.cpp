#include "orbit/fw/realtime.hpp"

#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

namespace orbit::fw {

namespace {

// Linux capability numbers (linux/capability.h).
constexpr int kCapIpcLock = 14;
constexpr int kCapSysNice = 23;

std::uint64_t effective_capabilities() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("CapEff:", 0) == 0) {
      return std::stoull(line.substr(7), nullptr, 16);
    }
  }
  return 0;
}

std::string errno_text(int err) {
  return std::string(std::strerror(err));
}

}  // namespace

RealtimePrivileges read_realtime_privileges() {
  RealtimePrivileges p;
  const std::uint64_t caps = effective_capabilities();
  p.cap_sys_nice = ((caps >> kCapSysNice) & 1u) != 0;
  p.cap_ipc_lock = ((caps >> kCapIpcLock) & 1u) != 0;
  rlimit rl{};
  if (getrlimit(RLIMIT_RTPRIO, &rl) == 0) {
    p.rlimit_rtprio = rl.rlim_cur == RLIM_INFINITY ? 99 : static_cast<long>(rl.rlim_cur);
  }
  if (getrlimit(RLIMIT_MEMLOCK, &rl) == 0) {
    p.memlock_unlimited = rl.rlim_cur == RLIM_INFINITY;
    p.rlimit_memlock_bytes = static_cast<long long>(rl.rlim_cur);
  }
  return p;
}

std::string missing_realtime_privileges(const RealtimePrivileges& p, int priority) {
  std::ostringstream msg;
  if (!p.cap_sys_nice && p.rlimit_rtprio < priority) {
    msg << "SCHED_FIFO priority " << priority
        << " needs CAP_SYS_NICE or RLIMIT_RTPRIO >= " << priority
        << " (this process: no CAP_SYS_NICE, RLIMIT_RTPRIO " << p.rlimit_rtprio
        << "); grant it with systemd LimitRTPRIO=" << priority << ", `ulimit -r " << priority
        << "` or by running as root\n";
  }
  if (!p.cap_ipc_lock && !p.memlock_unlimited) {
    msg << "mlockall needs CAP_IPC_LOCK or an unlimited RLIMIT_MEMLOCK (this process: no "
           "CAP_IPC_LOCK, RLIMIT_MEMLOCK "
        << p.rlimit_memlock_bytes / 1024
        << " KiB); grant it with systemd LimitMEMLOCK=infinity, `ulimit -l unlimited` or by "
           "running as root\n";
  }
  return msg.str();
}

std::string lock_process_memory(std::size_t heap_prefault_bytes) {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    return "mlockall(MCL_CURRENT | MCL_FUTURE): " + errno_text(errno);
  }
  // Freed memory stays in the arena (no trim), and big blocks come from the arena too (no mmap):
  // memory once touched stays mapped and locked. glibc always accepts both; a sanitizer's
  // allocator ignores mallopt, and MCL_FUTURE still locks what it maps, so the result is not
  // an error.
  mallopt(M_TRIM_THRESHOLD, -1);
  mallopt(M_MMAP_MAX, 0);
  auto* block = static_cast<volatile char*>(std::malloc(heap_prefault_bytes));
  if (block == nullptr) {
    return "cannot prefault " + std::to_string(heap_prefault_bytes >> 20) + " MiB of heap";
  }
  const long page = sysconf(_SC_PAGESIZE);
  for (std::size_t i = 0; i < heap_prefault_bytes; i += static_cast<std::size_t>(page)) {
    block[i] = 0;
  }
  std::free(const_cast<char*>(block));
  return "";
}

std::string make_this_thread_realtime(int priority, int cpu) {
  if (cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    const int err = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    if (err != 0) {
      return "pinning the RT thread to CPU " + std::to_string(cpu) + ": " + errno_text(err) +
             " (CPUs online: " + std::to_string(sysconf(_SC_NPROCESSORS_ONLN)) +
             "; loop.cpu in the config, or the unit's CPUAffinity=, must include it)";
    }
  }
  sched_param param{};
  param.sched_priority = priority;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (err != 0) {
    std::string msg = "SCHED_FIFO priority " + std::to_string(priority) +
                      " for the RT thread: " + errno_text(err);
    if (err == EPERM) {
      msg +=
          " (needs CAP_SYS_NICE or RLIMIT_RTPRIO; with both present, a kernel with "
          "CONFIG_RT_GROUP_SCHED also needs RT runtime for the service's cgroup, "
          "cpu.rt_runtime_us)";
    }
    return msg;
  }
  return "";
}

std::string keep_off_cpu(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  int err = pthread_getaffinity_np(pthread_self(), sizeof set, &set);
  if (err != 0) {
    return "reading the CPU affinity: " + errno_text(err);
  }
  if (cpu < 0 || !CPU_ISSET(cpu, &set) || CPU_COUNT(&set) < 2) {
    return "";
  }
  CPU_CLR(cpu, &set);
  err = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
  return err == 0
             ? ""
             : "keeping the non-RT threads off CPU " + std::to_string(cpu) + ": " + errno_text(err);
}

void prefault_stack(std::size_t bytes) noexcept {
  // alloca-free: a fixed maximum on this frame, of which `bytes` are written.
  constexpr std::size_t kMax = kRtStackPrefaultBytes;
  volatile char frame[kMax];
  const std::size_t n = bytes < kMax ? bytes : kMax;
  for (std::size_t i = 0; i < n; i += 4096) {
    frame[i] = 0;
  }
  // Read one byte back so the compiler must keep the frame (and the writes) as they are.
  [[maybe_unused]] const char last = frame[n > 0 ? n - 1 : 0];
}

}  // namespace orbit::fw
