#!/usr/bin/env bash
# Units.SyscallsAllowed: every system call orbitd makes in a run is allowed by orbitd.service's
# SystemCallFilter= lines. Otherwise the unit's seccomp filter would make that call fail with
# EPERM on the robot.
#   - The allowed set comes from the unit's own SystemCallFilter= lines, evaluated in order as
#     systemd does: the first line without "~" starts an allow-list, later lines add to it, and
#     "~" lines remove from it. Each @group is expanded recursively with
#     `systemd-analyze syscall-filter`.
#   - The calls made come from `strace -f -c` on orbitd with the arguments given.
#   - As a control, the computed set must contain the calls an RT CAN program needs
#     (sched_setscheduler, mlockall, socket, ...) and must not contain ones the unit denies
#     (setuid, reboot, ...). That shows the set was computed, not just left empty or full.
# usage: check_syscalls.sh [--extra-filter VALUE] [--rt-calls "CALL..."] UNIT_FILE ORBITD [ARGS...]
#   --extra-filter VALUE  act as if the unit had one more line SystemCallFilter=VALUE (the CTest
#                         Units.SyscallCheckCatchesDenied uses "~@file-system" to show that the
#                         check fails when a call orbitd makes is denied)
#   --rt-calls LIST       the run is a real-time run. With the RT privileges (root, or
#                         RLIMIT_RTPRIO >= 80 and RLIMIT_MEMLOCK unlimited, as the unit gives),
#                         every call in LIST must appear in the trace. That proves the RT path
#                         (sched_setscheduler, mlockall, ...) was exercised. Without them, --no-rt is
#                         appended, as for orbitd's other process tests, and a note says that the RT
#                         calls were not covered.
set -euo pipefail

usage="usage: check_syscalls.sh [--extra-filter VALUE] [--rt-calls LIST] UNIT_FILE ORBITD [ARGS...]"
extra=""
rt_calls=""
while [ $# -gt 0 ]; do
  case "$1" in
    --extra-filter) extra="${2:?--extra-filter needs a value}"; shift 2 ;;
    --rt-calls) rt_calls="${2:?--rt-calls needs a list}"; shift 2 ;;
    *) break ;;
  esac
done
unit="${1:?$usage}"
orbitd="${2:?$usage}"
shift 2
run_args=("$@")
if [ -n "$rt_calls" ]; then
  rtprio="$(ulimit -r)"; memlock="$(ulimit -l)"
  if [ "$(id -u)" -ne 0 ] && { [ "$rtprio" != unlimited ] && [ "$rtprio" -lt 80 ] || [ "$memlock" != unlimited ]; }; then
    echo "check_syscalls: note: no RT privileges (RLIMIT_RTPRIO $rtprio, RLIMIT_MEMLOCK $memlock): running with --no-rt, the RT calls ($rt_calls) are not covered"
    run_args+=(--no-rt)
    rt_calls=""
  fi
fi

for tool in systemd-analyze:systemd strace:strace; do
  if ! command -v "${tool%%:*}" >/dev/null 2>&1; then
    echo "check_syscalls: FAIL: ${tool%%:*} not found; install the Debian package '${tool#*:}'"; exit 1
  fi
done

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# The names of the system calls in one group, expanded recursively (a group lists its
# sub-groups as "@name" lines).
declare -A expanded_groups=()
expand() {
  local item="$1" line
  if [[ "$item" != @* ]]; then echo "$item"; return; fi
  [ -z "${expanded_groups[$item]:-}" ] || return 0
  expanded_groups[$item]=1
  local listing
  listing="$(systemd-analyze syscall-filter "$item" 2>/dev/null)" ||
    { echo "check_syscalls: FAIL: unknown syscall group $item" >&2; exit 1; }
  while IFS= read -r line; do
    line="${line#"${line%%[![:space:]]*}"}"
    case "$line" in
      ""|"#"*|"$item") ;;
      @*) expand "$line" ;;
      *) echo "$line" ;;
    esac
  done <<<"$listing"
}

declare -A allowed=()
allow_list_started=0
filters="$(grep -E '^SystemCallFilter=' "$unit" | sed 's/^SystemCallFilter=//')"
if [ -n "$extra" ]; then filters+=$'\n'"$extra"; fi
[ -n "$filters" ] || { echo "check_syscalls: FAIL: $unit has no SystemCallFilter= line"; exit 1; }
while IFS= read -r value; do
  deny=0
  if [[ "$value" == "~"* ]]; then deny=1; value="${value#\~}"; fi
  if [ "$deny" -eq 0 ]; then allow_list_started=1; fi
  for item in $value; do
    while IFS= read -r call; do
      [ -n "$call" ] || continue
      if [ "$deny" -eq 1 ]; then unset "allowed[$call]"; else allowed[$call]=1; fi
    done < <(expanded_groups=(); expand "$item")
  done
done <<<"$filters"
[ "$allow_list_started" -eq 1 ] || { echo "check_syscalls: FAIL: the unit has only a deny-list"; exit 1; }
echo "check_syscalls: the unit allows ${#allowed[@]} system calls"

control_fail=0
for call in sched_setscheduler sched_setaffinity mlockall socket bind sendto recvmsg \
            clock_nanosleep ioctl setrlimit prlimit64 futex; do
  [ -n "${allowed[$call]:-}" ] || { echo "check_syscalls: FAIL: control: $call is not allowed"; control_fail=1; }
done
for call in setuid setgroups reboot init_module chroot capset mount; do
  [ -z "${allowed[$call]:-}" ] || { echo "check_syscalls: FAIL: control: $call is allowed"; control_fail=1; }
done
[ "$control_fail" -eq 0 ] || exit 1

# strace's -c summary table: one row per call, the name in the last column.
if ! strace -f -c -o "$work/summary" "$orbitd" "${run_args[@]}" >"$work/run.log" 2>&1; then
  cat "$work/run.log"; echo "check_syscalls: FAIL: orbitd ${run_args[*]} failed under strace"; exit 1
fi
mapfile -t used < <(awk '$1 ~ /^[0-9.]+$/ && $NF != "total" {print $NF}' "$work/summary" | sort -u)
[ ${#used[@]} -gt 0 ] || { cat "$work/summary"; echo "check_syscalls: FAIL: strace saw no calls"; exit 1; }
denied=()
for call in "${used[@]}"; do
  [ -n "${allowed[$call]:-}" ] || denied+=("$call")
done
if [ ${#denied[@]} -gt 0 ]; then
  echo "check_syscalls: FAIL: orbitd ${run_args[*]} calls ${denied[*]}, which orbitd.service's SystemCallFilter= denies"
  exit 1
fi
missing=()
for call in $rt_calls; do
  printf '%s\n' "${used[@]}" | grep -qxF "$call" || missing+=("$call")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "check_syscalls: FAIL: the RT run made no ${missing[*]} call: the RT path was not exercised"
  exit 1
fi
echo "check_syscalls: all ${#used[@]} system calls of 'orbitd ${run_args[*]}' are allowed: ${used[*]}"
