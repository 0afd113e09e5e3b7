// Stand-in for orbitd in the VM test of the units (run_vm_test.sh). It is installed as
// /usr/bin/orbitd and started by the unchanged orbitd.service. It does, under the unit's sandbox,
// what orbitd does: it pins a thread to CPU 1 at SCHED_FIFO 80, calls mlockall, uses a CAN_RAW
// socket on can0, netlink and UDP, reads /etc/orbit, writes the state and log directories, and
// uses sd_notify. It also checks what the sandbox must forbid. It prints one
// "PROBE name: ok|FAIL detail" line per check to the journal.
// Run 1 stops feeding the watchdog after 2 s, so systemd must kill it (SIGABRT) and restart it.
// Run 2 feeds the watchdog until SIGINT and exits 0, like orbitd's controlled stop.
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <linux/netlink.h>
#include <net/if.h>
#include <netinet/in.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

static void rep(const char* what, int ok, const char* detail) {
  printf("PROBE %s: %s %s\n", what, ok ? "ok" : "FAIL", detail ? detail : "");
  fflush(stdout);
}
static int notify(const char* msg) {
  const char* p = getenv("NOTIFY_SOCKET");
  if (!p) return -1;
  struct sockaddr_un a = {.sun_family = AF_UNIX};
  strncpy(a.sun_path, p, sizeof a.sun_path - 1);
  if (a.sun_path[0] == '@') a.sun_path[0] = 0;
  int fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  socklen_t len = offsetof(struct sockaddr_un, sun_path) + strlen(p);
  int r = sendto(fd, msg, strlen(msg), 0, (struct sockaddr*)&a, len);
  close(fd);
  return r < 0 ? -1 : 0;
}
static volatile sig_atomic_t stop_sig = 0;
static void on_sig(int s) {
  stop_sig = s;
}
static void* rt_thread(void* arg) {
  (void)arg;
  char d[160];
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(1, &set);
  int e = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
  snprintf(d, sizeof d, "pin CPU 1: %s", strerror(e));
  rep("affinity", e == 0, d);
  struct sched_param sp = {.sched_priority = 80};
  int r = sched_setscheduler(0, SCHED_FIFO, &sp);
  snprintf(d, sizeof d, "sched_setscheduler FIFO 80: %s, policy now %d", r ? strerror(errno) : "0",
           sched_getscheduler(0));
  rep("sched_fifo", r == 0 && sched_getscheduler(0) == SCHED_FIFO, d);
  sp.sched_priority = 81;
  r = sched_setscheduler(0, SCHED_FIFO, &sp);
  snprintf(d, sizeof d, "FIFO 81 above LimitRTPRIO: %s", r ? strerror(errno) : "allowed");
  rep("rtprio_ceiling", r != 0, d);
  return NULL;
}
int main(void) {
  char d[256];
  signal(SIGINT, on_sig);
  signal(SIGTERM, on_sig);
  // Which start is this? A counter in the StateDirectory.
  int run = 0;
  FILE* f = fopen("/var/lib/orbit/runs", "r");
  if (f) {
    if (fscanf(f, "%d", &run) != 1) run = 0;
    fclose(f);
  }
  run++;
  f = fopen("/var/lib/orbit/runs", "w");
  rep("state_dir_write", f != NULL, "/var/lib/orbit/runs");
  if (f) {
    fprintf(f, "%d\n", run);
    fclose(f);
  }
  snprintf(d, sizeof d, "run %d uid %d euid %d", run, (int)getuid(), (int)geteuid());
  rep("identity", geteuid() != 0, d);
  FILE* st = fopen("/proc/self/status", "r");
  char line[256];
  while (st && fgets(line, sizeof line, st))
    if (!strncmp(line, "CapEff", 6) || !strncmp(line, "CapBnd", 6) ||
        !strncmp(line, "Cpus_allowed_list", 17) || !strncmp(line, "NoNewPrivs", 10) ||
        !strncmp(line, "Seccomp:", 8)) {
      line[strcspn(line, "\n")] = 0;
      rep("status", 1, line);
    }
  if (st) fclose(st);
  struct rlimit rl;
  getrlimit(RLIMIT_RTPRIO, &rl);
  snprintf(d, sizeof d, "RTPRIO %ld/%ld", (long)rl.rlim_cur, (long)rl.rlim_max);
  rep("rlimit", rl.rlim_cur == 80, d);
  int r = mlockall(MCL_CURRENT | MCL_FUTURE);
  snprintf(d, sizeof d, "%s", r ? strerror(errno) : "locked");
  rep("mlockall", r == 0, d);
  pthread_t t;
  pthread_create(&t, NULL, rt_thread, NULL);
  pthread_join(t, NULL);
  // CAN
  int s = socket(AF_CAN, SOCK_RAW, CAN_RAW);
  snprintf(d, sizeof d, "%s", s < 0 ? strerror(errno) : "socket");
  rep("can_socket", s >= 0, d);
  if (s >= 0) {
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    strcpy(ifr.ifr_name, "can0");
    r = ioctl(s, SIOCGIFINDEX, &ifr);
    snprintf(d, sizeof d, "SIOCGIFINDEX can0: %s", r ? strerror(errno) : "ok");
    rep("can_ifindex", r == 0, d);
    struct sockaddr_can a = {.can_family = AF_CAN, .can_ifindex = ifr.ifr_ifindex};
    r = bind(s, (struct sockaddr*)&a, sizeof a);
    snprintf(d, sizeof d, "bind can0: %s", r ? strerror(errno) : "ok");
    rep("can_bind", r == 0, d);
    int one = 1;
    setsockopt(s, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &one, sizeof one);
    struct can_frame fr = {.can_id = 0x123, .can_dlc = 2, .data = {1, 2}};
    r = write(s, &fr, sizeof fr);
    snprintf(d, sizeof d, "write: %d %s", r, r < 0 ? strerror(errno) : "");
    rep("can_write", r == sizeof fr, d);
    struct can_frame in;
    struct timeval tv = {1, 0};
    setsockopt(s, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    r = read(s, &in, sizeof in);
    snprintf(d, sizeof d, "read own frame: %d id 0x%x", r, r > 0 ? in.can_id : 0);
    rep("can_read", r == sizeof in && in.can_id == 0x123, d);
    int txq = 0;
    memset(&ifr, 0, sizeof ifr);
    strcpy(ifr.ifr_name, "can0");
    ioctl(s, SIOCGIFTXQLEN, &ifr);
    txq = ifr.ifr_qlen;
    snprintf(d, sizeof d, "can0 txqueuelen %d", txq);
    rep("can_txqueuelen", txq == 32, d);
  }
  int n = socket(AF_NETLINK, SOCK_RAW, NETLINK_ROUTE);
  rep("netlink_socket", n >= 0, n < 0 ? strerror(errno) : "");
  int u = socket(AF_INET, SOCK_DGRAM, 0);
  struct sockaddr_in sa = {.sin_family = AF_INET};
  r = u >= 0 ? bind(u, (struct sockaddr*)&sa, sizeof sa) : -1;
  rep("udp_socket_bind", r == 0, r ? strerror(errno) : "");
  int pk = socket(AF_PACKET, SOCK_RAW, 0);
  snprintf(d, sizeof d, "AF_PACKET: %s", pk < 0 ? strerror(errno) : "allowed");
  rep("af_packet_denied", pk < 0, d);
  r = setuid(0);
  snprintf(d, sizeof d, "setuid(0): %s", r ? strerror(errno) : "allowed");
  rep("setuid_denied", r != 0, d);
  int fd = open("/etc/orbit/orbitd.yaml", O_RDONLY);
  rep("read_config", fd >= 0, fd < 0 ? strerror(errno) : "/etc/orbit/orbitd.yaml");
  fd = open("/etc/orbit/x", O_WRONLY | O_CREAT, 0600);
  snprintf(d, sizeof d, "write /etc/orbit: %s", fd < 0 ? strerror(errno) : "allowed");
  rep("etc_readonly", fd < 0, d);
  fd = open("/var/log/orbit/run.csv", O_WRONLY | O_CREAT, 0600);
  rep("logs_dir_write", fd >= 0, fd < 0 ? strerror(errno) : "/var/log/orbit/run.csv");
  fd = open("/proc/sys/kernel/sched_rt_runtime_us", O_RDONLY);
  rep("read_proc_sys", fd >= 0, fd < 0 ? strerror(errno) : "");
  r = notify("READY=1");
  rep("notify_ready", r == 0, r ? strerror(errno) : "");
  const char* wd = getenv("WATCHDOG_USEC");
  snprintf(d, sizeof d, "WATCHDOG_USEC=%s", wd ? wd : "unset");
  rep("watchdog_usec", wd && atol(wd) == 1000000, d);
  if (run == 1) {
    // Feed the watchdog for 2 s, then stop feeding: systemd must kill and restart us.
    for (int i = 0; i < 8; i++) {
      notify("WATCHDOG=1");
      usleep(250000);
    }
    rep("stop_feeding_watchdog", 1, "expect SIGABRT within 1 s");
    for (;;) pause();
  }
  // Later runs: feed the watchdog until SIGINT/SIGTERM, then exit 0 like the controlled stop.
  while (!stop_sig) {
    notify("WATCHDOG=1");
    usleep(250000);
  }
  notify("STOPPING=1");
  snprintf(d, sizeof d, "signal %d (%s)", (int)stop_sig, stop_sig == SIGINT ? "SIGINT" : "other");
  rep("stop_signal", stop_sig == SIGINT, d);
  return 0;
}
