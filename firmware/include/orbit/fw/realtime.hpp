// Making a process and one thread real-time on Linux: memory locked and prefaulted, the RT thread
// SCHED_FIFO at a configured priority and pinned to one CPU (DESIGN §3). Init-time code: it
// allocates its messages and is called before the loop starts. Every failure names the privilege
// or setting that is missing, since that is what the person at the robot has to fix.
#pragma once

#include <cstddef>
#include <string>

namespace orbit::fw {

// What the process may do, read from its rlimits and effective capabilities.
struct RealtimePrivileges {
  bool cap_sys_nice = false;  // may set any SCHED_FIFO priority
  bool cap_ipc_lock = false;  // may lock any amount of memory
  long rlimit_rtprio = 0;     // highest SCHED_FIFO priority allowed without CAP_SYS_NICE
  bool memlock_unlimited = false;
  long long rlimit_memlock_bytes = 0;
};
RealtimePrivileges read_realtime_privileges();

// "" when the process can run its RT thread at `priority` with all memory locked; otherwise what
// is missing and how to grant it (root, capabilities, systemd Limit*= or ulimit), one line each.
std::string missing_realtime_privileges(const RealtimePrivileges& p, int priority);

// Process-wide, before the threads start: mlockall(MCL_CURRENT | MCL_FUTURE); glibc malloc told to
// never return memory to the kernel nor serve large blocks by mmap (either would page-fault later
// on the RT path); then heap_prefault_bytes allocated, touched and freed so the arena is resident.
// Returns "" or the error.
std::string lock_process_memory(std::size_t heap_prefault_bytes);

// On the calling thread: SCHED_FIFO at priority, pinned to cpu (cpu < 0: not pinned). Returns ""
// or the error (e.g. EPERM from a cgroup without RT runtime).
std::string make_this_thread_realtime(int priority, int cpu);

// On the calling thread (and the threads it starts afterwards, which inherit it): every CPU it
// may use except `cpu`, so the non-RT threads never compete with the RT thread for its CPU. Does
// nothing when `cpu` is the only one. Returns "" or the error.
std::string keep_off_cpu(int cpu);

// Touches `bytes` of the calling thread's stack so the pages exist (and are locked) before the
// loop runs. noexcept, no heap; the size must stay well inside the thread's stack.
void prefault_stack(std::size_t bytes) noexcept;

inline constexpr std::size_t kRtStackPrefaultBytes = std::size_t{256} * 1024;
inline constexpr std::size_t kHeapPrefaultBytes = std::size_t{64} * 1024 * 1024;

}  // namespace orbit::fw
