#!/usr/bin/env bash
# CI check of the systemd units in config/systemd/ (issue 5, item 7).
#
#   tools/check_units.sh [--units-dir DIR] [--threshold N]   check the units (default: config/systemd)
#   tools/check_units.sh --self-test                          prove the check fails on broken units
#
# 1. systemd-analyze verify on every unit in an alternate root (--root=), with the machine's
#    /usr/lib/systemd/system and a stub for every binary the units execute. Systemd only warns
#    about typos such as "LimitMEMLOK" and still exits 0, so ANY output on stderr fails the check.
# 2. Settings orbitd.service must have (the issue's list) and must not have. Several hardening
#    lines are implied by others (DynamicUser= implies ProtectSystem=strict), so dropping one does
#    not change the score. Only an explicit list catches that.
# 3. systemd-analyze security --offline=yes --threshold=N on orbitd.service and on the
#    orbit-can@ instances. The exposure is printed on a 0-10 scale (1.5). --threshold takes it
#    times ten (15) and fails when the score is above N.
# Exit status 0: all checks passed. 1: a check failed, or systemd-analyze is missing. 2: bad usage.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
units_dir="$repo/config/systemd"
# Measured exposure of orbitd.service with systemd 252 (Debian 12): 1.5, i.e. 15. The threshold is
# the measured score itself, not one above. Single regressions cost 0.1 (e.g. dropping
# ProtectHome=yes gives 1.6), so any higher threshold would let one of them through.
threshold=15
# The same rule for orbit-can@.service (measured 2.4).
threshold_can=24
self_test=0

usage() { sed -n '2,5p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }

while [ $# -gt 0 ]; do
  case "$1" in
    --units-dir) units_dir="${2:?--units-dir needs a directory}"; shift 2 ;;
    --threshold) threshold="${2:?--threshold needs a number}"; shift 2 ;;
    --self-test) self_test=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "check_units: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done

fail() { echo "check_units: FAIL: $*" >&2; exit 1; }
indent() { sed 's/^/    /'; }

# A missing tool is a failure, not a skip: CI installs the package, and a check that silently
# does not run proves nothing.
if ! command -v systemd-analyze >/dev/null 2>&1; then
  fail "systemd-analyze not found; install the Debian package 'systemd' (apt-get install systemd)"
fi
if [ ! -d /usr/lib/systemd/system ]; then
  fail "/usr/lib/systemd/system not found; install the Debian package 'systemd'"
fi

# ---------------------------------------------------------------------------------------------
# --self-test: the checker must pass on the real units and fail, with the right message, on
# each deliberately broken copy.
if [ "$self_test" -eq 1 ]; then
  work="$(mktemp -d)"
  trap 'rm -rf "$work"' EXIT
  failures=0

  # expect_fail NAME PATTERN: run the checker on $work/NAME and require a failure whose output
  # matches PATTERN (so it failed for the reason under test, not for some other one).
  expect_fail() {
    local name="$1" pattern="$2" out rc=0
    out="$(bash "${BASH_SOURCE[0]}" --units-dir "$work/$name" --threshold "$threshold" 2>&1)" || rc=$?
    if [ "$rc" -eq 0 ]; then
      echo "self-test: FAIL: $name: the checker passed a broken unit"; failures=$((failures + 1))
    elif ! grep -qE -- "$pattern" <<<"$out"; then
      echo "self-test: FAIL: $name: failed, but without /$pattern/ in its output:"
      indent <<<"$out"; failures=$((failures + 1))
    else
      echo "self-test: ok: $name fails as it must ($(grep -m1 -E -- "$pattern" <<<"$out"))"
    fi
  }
  # variant NAME FILE SED-SCRIPT: a copy of the units with one file edited.
  variant() {
    local name="$1" file="$2" script="$3"
    mkdir -p "$work/$name"
    cp "$units_dir"/* "$work/$name/"
    sed -i -e "$script" "$work/$name/$file"
    if cmp -s "$units_dir/$file" "$work/$name/$file"; then
      echo "self-test: FAIL: $name: the edit '$script' changed nothing in $file"
      failures=$((failures + 1))
    fi
  }

  if out="$(bash "${BASH_SOURCE[0]}" --units-dir "$units_dir" --threshold "$threshold" 2>&1)"; then
    echo "self-test: ok: the real units pass"
  else
    echo "self-test: FAIL: the real units do not pass:"; indent <<<"$out"
    failures=$((failures + 1))
  fi

  # A typo systemd only warns about (exit 0): caught by the stderr rule.
  variant typo_key orbitd.service 's/^LimitMEMLOCK=/LimitMEMLOK=/'
  expect_fail typo_key "Unknown key 'LimitMEMLOK'"
  # A bad value: systemd ignores the line with a warning.
  variant bad_value orbitd.service 's/^Restart=on-failure/Restart=on-failur/'
  expect_fail bad_value "on-failur"
  # The CAN template is checked too, through its instances.
  variant typo_can orbit-can@.service 's/^RemainAfterExit=/RemainAfterExt=/'
  expect_fail typo_can "Unknown key 'RemainAfterExt'"
  # A weaker sandbox raises the exposure score above the threshold.
  variant weaker orbitd.service '/^ProtectHome=/d'
  expect_fail weaker "exposure .* above the threshold"
  variant weaker_can orbit-can@.service '/^ProtectKernelModules=/d'
  expect_fail weaker_can "orbit-can@can0.service exposure .* above the threshold"
  # A dropped line that is implied by another one leaves the score unchanged: the policy catches it.
  variant implied orbitd.service '/^NoNewPrivileges=/d'
  expect_fail implied "NoNewPrivileges=yes"
  # An executable found through PATH: the stubs (and the unit's behaviour) need absolute paths.
  variant relative_exec orbit-can@.service 's|^ExecStop=/usr/bin/ip|ExecStop=ip|'
  expect_fail relative_exec "'ip' in 'ExecStop=ip.*not an absolute path"
  # CPUSchedulingPolicy= would make every thread FIFO.
  variant fifo orbitd.service 's/^LimitRTPRIO=80/&\nCPUSchedulingPolicy=fifo/'
  expect_fail fifo "CPUSchedulingPolicy"

  if [ "$failures" -ne 0 ]; then
    echo "self-test: $failures case(s) failed"; exit 1
  fi
  echo "self-test: all cases behaved as expected"
  exit 0
fi

# ---------------------------------------------------------------------------------------------
# The check.
shopt -s nullglob
units=("$units_dir"/*.service)
shopt -u nullglob
[ ${#units[@]} -gt 0 ] || fail "no *.service files in $units_dir"
[ -f "$units_dir/orbitd.service" ] || fail "$units_dir/orbitd.service not found"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
root="$work/root"
unitdir="$root/usr/lib/systemd/system"
mkdir -p "$root/usr/lib/systemd" "$root/etc/systemd/system"
# The distribution's units, so that dependencies such as multi-user.target and the device units
# resolve as they would on the robot.
cp -a /usr/lib/systemd/system "$root/usr/lib/systemd/"
cp "${units[@]}" "$unitdir/"

# A stub for every binary the units execute: ExecStart=, ExecStop=, ... with systemd's
# prefixes (-, @, :, +, !) removed. verify reports "is not executable" for a missing one. The
# paths must be absolute so that the unit behaves the same whatever PATH systemd has.
while IFS= read -r line; do
  cmd="${line#*=}"
  while [[ "$cmd" == [-@:+!]* ]]; do cmd="${cmd:1}"; done
  bin="${cmd%% *}"
  case "$bin" in
    /*) ;;
    *) fail "executable '$bin' in '$line' is not an absolute path" ;;
  esac
  mkdir -p "$root$(dirname "$bin")"
  printf '#!/bin/sh\nexit 0\n' >"$root$bin"
  chmod 755 "$root$bin"
done < <(grep -hE '^Exec[A-Za-z]*=' "${units[@]}")

# What to verify: every plain unit, and each template (name@.service) as the instances the other
# units refer to, so that %i is expanded as it will be. A template nobody refers to is verified
# as instance "check0".
targets=()
for u in "${units[@]}"; do
  base="$(basename "$u")"
  if [[ "$base" == *@.service ]]; then
    stem="${base%@.service}"
    mapfile -t insts < <(grep -ohE "${stem}@[A-Za-z0-9_.-]+\.service" "${units[@]}" | sort -u)
    [ ${#insts[@]} -gt 0 ] || insts=("${stem}@check0.service")
    for i in "${insts[@]}"; do targets+=("$unitdir/$i"); done
  else
    targets+=("$unitdir/$base")
  fi
done

echo "check_units: systemd-analyze verify ${targets[*]##*/}"
rc=0
systemd-analyze verify --root="$root" --man=no "${targets[@]}" >"$work/verify.out" 2>"$work/verify.err" || rc=$?
cat "$work/verify.out"
if [ "$rc" -ne 0 ] || [ -s "$work/verify.err" ]; then
  echo "check_units: systemd-analyze verify (exit $rc) printed on stderr:" >&2
  sed "s|$root||g" "$work/verify.err" >&2
  fail "systemd-analyze verify is not clean"
fi
echo "check_units: verify clean"

# Settings orbitd.service must carry (issue 5 item 7, rt-linux-notes §3), as exact lines, and
# settings it must not carry.
svc="$units_dir/orbitd.service"
required=(
  "Type=notify"
  "NotifyAccess=main"
  "Restart=on-failure"
  "LimitMEMLOCK=infinity"
  "LimitRTTIME=infinity"
  "ProtectSystem=strict"
  "NoNewPrivileges=yes"
  "RestrictRealtime=no"
  "RestrictAddressFamilies=AF_CAN AF_NETLINK AF_UNIX AF_INET AF_INET6"
  "ExecStart=/usr/bin/orbitd --config /etc/orbit/orbitd.yaml --hal can"
)
required_keys=(WatchdogSec LimitRTPRIO CPUAffinity)
forbidden_keys=(CPUSchedulingPolicy CPUSchedulingPriority CPUWeight CPUQuota CPUShares)
problems=()
for l in "${required[@]}"; do
  grep -qxF -- "$l" "$svc" || problems+=("missing line '$l'")
done
for k in "${required_keys[@]}"; do
  grep -qE "^$k=[^[:space:]]" "$svc" || problems+=("missing $k=")
done
for k in "${forbidden_keys[@]}"; do
  if grep -qE "^$k=" "$svc"; then problems+=("$k= must not be set (see the comments in orbitd.service)"); fi
done
if [ ${#problems[@]} -gt 0 ]; then
  printf 'check_units: orbitd.service: %s\n' "${problems[@]}" >&2
  fail "orbitd.service does not carry the required settings"
fi
echo "check_units: orbitd.service carries the required settings"

# security UNIT THRESHOLD: the exposure score of one unit, failing above THRESHOLD.
security() {
  local unit="$1" limit="$2" rc=0 score
  systemd-analyze security --offline=yes --root="$root" --threshold="$limit" \
    "$unitdir/$unit" >"$work/security.out" 2>"$work/security.err" || rc=$?
  score="$(grep -oE 'Overall exposure level for [^:]+: [0-9.]+' "$work/security.out" | grep -oE '[0-9.]+$' || true)"
  if [ -z "$score" ]; then
    cat "$work/security.out" "$work/security.err" >&2
    fail "no exposure score for $unit from systemd-analyze security"
  fi
  if [ "$rc" -ne 0 ]; then
    grep -E '^✗' "$work/security.out" >&2 || true
    cat "$work/security.err" >&2
    fail "$unit exposure $score is above the threshold $limit (/10)"
  fi
  echo "check_units: $unit exposure $score (threshold $limit, i.e. $(awk "BEGIN{print $limit/10}"))"
}
security orbitd.service "$threshold"
# The CAN bring-up unit runs ip as root with CAP_NET_ADMIN. It needs the host network and the
# ip binary, so its sandbox is looser. Measured 2.4; it is gated the same way.
for t in "${targets[@]}"; do
  case "${t##*/}" in orbit-can@*.service) security "${t##*/}" "$threshold_can" ;; esac
done
echo "check_units: all checks passed"
