#!/usr/bin/env bash
# The units under a real systemd: boots Debian 12 (systemd 252, Debian's generic 6.1 kernel) in
# qemu, installs the youbot-orbit .deb, and runs the unchanged orbitd.service with rtprobe.c
# standing in for /usr/bin/orbitd. It checks what systemd-analyze cannot:
#   - the sandbox lets orbitd do its job: a dynamic non-root user with no capabilities gets
#     SCHED_FIFO 80 on CPU 1 (81 is refused), mlockall, CAN_RAW on can0 (a vcan named can0),
#     netlink, UDP, read access to /etc/orbit, and write access to /var/lib/orbit and /var/log/orbit;
#   - the sandbox forbids what it must: AF_PACKET, setuid, writing /etc/orbit;
#   - Type=notify and the watchdog: READY=1 activates the unit, WATCHDOG_USEC is 1 s, and a
#     process that stops pinging is killed with SIGABRT and restarted;
#   - stop: SIGINT reaches orbitd and a clean exit leaves Result=success, ExecMainStatus=0;
#   - Requires=/After= on the bus units: stopping orbit-can@can1 stops orbitd first;
#   - StartLimitBurst=3: a 4th start within 60 s is refused;
#   - orbit-can@: txqueuelen 32 and link up on start, link down on stop. vcan has no bit timing,
#     so inside the VM a drop-in replaces only the `type can bitrate 1000000 restart-ms 100` step.
#     That step needs real CAN hardware.
#
# Not part of CTest: it downloads about 170 MB (debootstrap of bookworm and the kernel package)
# and takes 2-3 minutes (most of it debootstrap; the boot under TCG takes about 40 s).
# Downloads are cached in WORK_DIR.
#   usage: test/units/vm/run_vm_test.sh DEB [WORK_DIR]      (as root)
#   e.g.   (cd build/units && cpack -G DEB) && bash test/units/vm/run_vm_test.sh \
#              build/units/youbot-orbit_0.1.0_amd64.deb
# Needs the Debian packages qemu-system-x86 debootstrap cpio gcc. It prints each PROBE/RUNNER
# line and exits 0 only if every check passed.
set -euo pipefail

deb="$(realpath "${1:?usage: run_vm_test.sh DEB [WORK_DIR]}")"
work="${2:-/tmp/orbit-units-vm}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
for tool in qemu-system-x86_64:qemu-system-x86 debootstrap:debootstrap cpio:cpio gcc:gcc; do
  command -v "${tool%%:*}" >/dev/null 2>&1 ||
    { echo "run_vm_test: FAIL: ${tool%%:*} not found; install the Debian package '${tool#*:}'"; exit 1; }
done
[ "$(id -u)" -eq 0 ] || { echo "run_vm_test: FAIL: needs root (debootstrap, chroot)"; exit 1; }
mkdir -p "$work"
cd "$work"

# --- base system and kernel (cached) ----------------------------------------------------------
if [ ! -f base.done ]; then
  rm -rf base
  debootstrap --variant=minbase --include=systemd,systemd-sysv,iproute2,kmod,udev bookworm base \
    http://deb.debian.org/debian >debootstrap.log 2>&1 ||
    { tail -20 debootstrap.log; echo "run_vm_test: FAIL: debootstrap"; exit 1; }
  touch base.done
fi
kpkg="$(apt-cache depends linux-image-amd64 | awk '/Depends: linux-image-[0-9]/{print $2; exit}')"
kver="${kpkg#linux-image-}"
if [ ! -f "kern/boot/vmlinuz-$kver" ]; then
  rm -rf kern && mkdir kern
  apt-get download "$kpkg" >/dev/null
  # Only the kernel image and the CAN modules (the generic flavour has them, the cloud one not).
  dpkg-deb --fsys-tarfile "${kpkg}"_*.deb | tar -x -C kern --wildcards './boot/vmlinuz-*' \
    './lib/modules/*/kernel/net/can/*' './lib/modules/*/kernel/drivers/net/can/*' \
    './lib/modules/*/modules.*'
fi

# --- the tested root: base + the .deb + the probe + VM-only units --------------------------------
rm -rf root
cp -a base root
dpkg -x "$deb" root
gcc -O2 -Wall -Wextra -o root/usr/bin/orbitd "$here/rtprobe.c" -lpthread
cp -a kern/lib/modules root/usr/lib/
chroot root /sbin/depmod "$kver"
etc=root/etc/systemd/system
mkdir -p "$etc/orbit-can@.service.d" "$etc/multi-user.target.wants" root/usr/local/bin
cat >"$etc/orbit-can@.service.d/vcan.conf" <<'EOF'
# VM only: vcan has no bit timing, so the bitrate step is replaced; the rest of the unit is kept.
[Service]
ExecStart=
ExecStart=/usr/bin/ip link set %i txqueuelen 32 up
EOF
cat >"$etc/vm-vcan.service" <<'EOF'
[Unit]
Description=VM: vcan interfaces named can0 and can1
Before=orbit-can@can0.service orbit-can@can1.service
[Service]
Type=oneshot
RemainAfterExit=yes
ExecStart=/sbin/modprobe vcan
ExecStart=/sbin/modprobe can-raw
ExecStart=/usr/bin/ip link add can0 type vcan
ExecStart=/usr/bin/ip link add can1 type vcan
EOF
cat >"$etc/vm-runner.service" <<'EOF'
[Unit]
Description=VM: exercise orbitd.service and report
After=orbitd.service vm-vcan.service
[Service]
Type=oneshot
ExecStart=/usr/local/bin/vm-runner.sh
StandardOutput=journal+console
StandardError=journal+console
EOF
cat >root/usr/local/bin/vm-runner.sh <<'EOF'
#!/bin/sh
say() { echo "RUNNER $*"; }
prop() { systemctl show orbitd -p "$1" --value; }
i=0
while [ $i -lt 60 ]; do
  [ "$(prop NRestarts)" -ge 1 ] && [ "$(prop ActiveState)" = active ] && break
  sleep 1; i=$((i + 1))
done
say "restarted: NRestarts=$(prop NRestarts) ActiveState=$(prop ActiveState) User=$(prop User)"
say "watchdog: WatchdogUSec=$(prop WatchdogUSec)"
systemctl stop orbitd
say "stopped: Result=$(prop Result) ExecMainStatus=$(prop ExecMainStatus)"
say "can0: $(ip -o link show can0 | grep -o 'state [A-Z]*.*qlen [0-9]*')"
systemctl start orbitd
systemctl stop orbit-can@can1
say "after stopping orbit-can@can1: orbitd ActiveState=$(prop ActiveState)"
say "can1: $(ip -o link show can1 | grep -o '<[^>]*>')"
if systemctl start orbitd 2>/dev/null; then r=started; else r=refused; fi
say "4th start within 60 s: $r Result=$(prop Result)"
journalctl -b -o cat -u orbitd | grep -E "PROBE|Watchdog timeout|status=6/ABRT|Scheduled restart" | sed 's/^/RUNNER journal: /'
say done
systemctl poweroff -ff
EOF
chmod 755 root/usr/local/bin/vm-runner.sh
for u in vm-vcan.service vm-runner.service; do ln -sf "/etc/systemd/system/$u" "$etc/multi-user.target.wants/$u"; done
ln -sf /usr/lib/systemd/system/orbitd.service "$etc/multi-user.target.wants/orbitd.service"
rm -rf root/usr/share/man root/usr/share/locale root/var/lib/apt/lists/*
: >root/etc/machine-id
(cd root && find . | cpio -o -H newc 2>/dev/null | gzip -1 >../initrd.gz)

# --- boot --------------------------------------------------------------------------------------------
# -smp 2: orbitd pins its RT thread to CPU 1. The whole tree is the initramfs; systemd is PID 1.
timeout 600 qemu-system-x86_64 -accel tcg,thread=multi -cpu max -smp 2 -m 2048 -nodefaults \
  -display none -serial stdio -no-reboot -kernel "kern/boot/vmlinuz-$kver" -initrd initrd.gz \
  -append "console=ttyS0 panic=-1 rdinit=/sbin/init systemd.show_status=0 loglevel=3" \
  >vm.log 2>&1 || true
grep -a -oE '(RUNNER|PROBE) .*' vm.log | tr -d '\r' >report.txt || true
cat report.txt

# --- verdict -------------------------------------------------------------------------------------
failures=0
need() { grep -qE -- "$1" report.txt || { echo "run_vm_test: FAIL: no line matching /$1/"; failures=$((failures + 1)); }; }
if grep -q 'PROBE .*: FAIL' report.txt; then
  echo "run_vm_test: FAIL: probe checks failed:"; grep 'PROBE .*: FAIL' report.txt; failures=$((failures + 1))
fi
need 'RUNNER done'
need 'restarted: NRestarts=1 ActiveState=active User=orbit'
need 'watchdog: WatchdogUSec=1s'
need 'Watchdog timeout \(limit 1s\)'
need 'status=6/ABRT'
need 'stopped: Result=success ExecMainStatus=0'
need 'can0: .*qlen 32'
need 'after stopping orbit-can@can1: orbitd ActiveState=inactive'
need 'can1: <NOARP>'
need '4th start within 60 s: refused'
# Three runs (the watchdog-killed one, its restart, the manual start), each with every probe.
runs="$(grep -c 'PROBE identity: ok run' report.txt || true)"
[ "$runs" -eq 3 ] || { echo "run_vm_test: FAIL: $runs probe runs, expected 3"; failures=$((failures + 1)); }
need 'PROBE sched_fifo: ok'
need 'PROBE can_read: ok'
need 'PROBE stop_signal: ok signal 2 \(SIGINT\)'
if [ "$failures" -ne 0 ]; then echo "run_vm_test: $failures failure(s); full console in $work/vm.log"; exit 1; fi
echo "run_vm_test: all checks passed"
