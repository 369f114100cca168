#!/usr/bin/env bash
# Runs a command where SocketCAN works: natively when the host kernel has vcan,
# otherwise inside a small qemu VM booting Debian's own kernel package.
#
#   run-in-vm.sh --build-dir DIR [--source-dir DIR] [--work-dir DIR] [--timeout S] [--mode auto|vm|native] -- CMD [ARGS...]
#
# In the VM the host root is shared read-only and the build dir read-write (9p); the
# guest chroots into the host root, so CMD runs the very binaries the host built, with
# vcan0 and vcan1 up (MTU 16, classic CAN). The exit status is CMD's; a VM that panics,
# hangs or never reports a result is a failure, never a silent pass.
#
# Environment: LLRR_VCAN_MODE (auto|vm|native), LLRR_VM_TIMEOUT (s, default 600),
# LLRR_VM_KERNEL (path to a vmlinuz), LLRR_VM_MEM (MiB, default 1024),
# LLRR_VM_CPUS (default 1), LLRR_VM_ACCEL (kvm|tcg; default: probe /dev/kvm once),
# LLRR_VM_KEEP=1 keeps the per-run folder.
# GTEST_*, CTEST_*, LLRR_* and the sanitizer options (ASAN_, UBSAN_, LSAN_OPTIONS) are
# forwarded to CMD.
set -euo pipefail

self_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
prog=run-in-vm
mode=${LLRR_VCAN_MODE:-auto}
timeout_s=${LLRR_VM_TIMEOUT:-600}
build_dir=""
work_dir=""
# The source tree (boards, test data): this script lives in <src>/tests/vcan/vm/.
source_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd -P)

usage() {
  sed -n '5p' "${BASH_SOURCE[0]}" | sed 's/^#  *//' >&2
  exit 2
}
fail() {
  echo "$prog: FAILED: $*" >&2
  exit 1
}

while (($#)); do
  case "$1" in
    --build-dir) build_dir=$2; shift 2 ;;
    --work-dir) work_dir=$2; shift 2 ;;
    --source-dir) source_dir=$2; shift 2 ;;
    --timeout) timeout_s=$2; shift 2 ;;
    --mode) mode=$2; shift 2 ;;
    --) shift; break ;;
    -h|--help) usage ;;
    -*) echo "$prog: unknown option $1" >&2; usage ;;
    *) break ;;
  esac
done
(($#)) || usage
[[ -n "$build_dir" ]] || build_dir=$PWD
[[ -d "$build_dir" ]] || fail "build dir $build_dir does not exist"
build_dir=$(cd "$build_dir" && pwd -P)
[[ -n "$work_dir" ]] || work_dir=$build_dir/vcan-vm
mkdir -p "$work_dir"
work_dir=$(cd "$work_dir" && pwd -P)
case "$work_dir/" in
  "$build_dir"/*) ;;
  *) fail "work dir $work_dir must lie inside the build dir $build_dir (the guest sees only that)" ;;
esac

# ---------------------------------------------------------------- native SocketCAN
find_ip() {
  command -v ip 2>/dev/null || { [[ -x /usr/sbin/ip ]] && echo /usr/sbin/ip; } || { [[ -x /sbin/ip ]] && echo /sbin/ip; } || true
}

created_ifaces=()
cleanup_native() {
  local ifc
  for ifc in "${created_ifaces[@]}"; do "$ipcmd" link del dev "$ifc" 2>/dev/null || true; done
}

# True when vcan0 exists on the host or can be made here (needs CAP_NET_ADMIN).
# Interfaces made here are removed again afterwards; existing ones are left alone.
native_vcan_ready() {
  ipcmd=$(find_ip)
  [[ -n "$ipcmd" ]] || return 1
  if [[ ! -e /sys/class/net/vcan0 ]]; then
    "$ipcmd" link add dev vcan0 type vcan 2>/dev/null || return 1
    created_ifaces+=(vcan0)
    trap cleanup_native EXIT
  fi
  if [[ ! -e /sys/class/net/vcan1 ]] && "$ipcmd" link add dev vcan1 type vcan 2>/dev/null; then
    created_ifaces+=(vcan1)
  fi
  local ifc
  for ifc in "${created_ifaces[@]}"; do "$ipcmd" link set dev "$ifc" mtu 16 up || return 1; done
  grep -q '^1$' "/sys/class/net/vcan0/carrier" 2>/dev/null ||
    "$ipcmd" link set dev vcan0 up 2>/dev/null ||
    echo "$prog: warning: vcan0 exists but is down and cannot be raised here" >&2
  return 0
}

case "$mode" in
  auto) if native_vcan_ready; then mode=native; else mode=vm; fi ;;
  native) native_vcan_ready || fail "--mode native, but vcan0 neither exists nor can be created on this host" ;;
  vm) ;;
  *) fail "unknown mode '$mode' (auto, vm or native)" ;;
esac

if [[ "$mode" == native ]]; then
  echo "$prog: host kernel has SocketCAN (vcan0 present); running natively: $*"
  set +e
  "$@"
  rc=$?
  set -e
  echo "$prog: native run finished, rc=$rc"
  exit "$rc"
fi

# ---------------------------------------------------------------- VM prerequisites
# Each missing piece names the Debian package that provides it: CI must fail, not skip.
qemu=$(command -v qemu-system-x86_64 || true)
[[ -n "$qemu" ]] || fail "qemu-system-x86_64 not found: install Debian package qemu-system-x86"
command -v cpio >/dev/null || fail "cpio not found: install Debian package cpio"
command -v gzip >/dev/null || fail "gzip not found: install Debian package gzip"
command -v timeout >/dev/null || fail "timeout not found: install Debian package coreutils"
busybox=/bin/busybox
[[ -x "$busybox" ]] || fail "$busybox not found: install Debian package busybox-static"
if command -v readelf >/dev/null && readelf -l "$busybox" 2>/dev/null | grep -q 'interpreter'; then
  fail "$busybox is dynamically linked: install Debian package busybox-static"
fi

kernel=${LLRR_VM_KERNEL:-}
if [[ -z "$kernel" ]]; then
  # Newest Debian kernel that has its modules installed next to it.
  while read -r k; do
    v=${k#/boot/vmlinuz-}
    if [[ -f "/lib/modules/$v/modules.dep" ]]; then kernel=$k; break; fi
  done < <(ls -1 /boot/vmlinuz-* 2>/dev/null | sort -rV)
fi
[[ -n "$kernel" ]] || fail "no /boot/vmlinuz-* with matching /lib/modules: install Debian package linux-image-amd64"
[[ -r "$kernel" ]] || fail "$kernel is not readable by $(id -un)"
kver=${kernel##*/vmlinuz-}
moddir=/lib/modules/$kver
[[ -f "$moddir/modules.dep" ]] || fail "$moddir/modules.dep missing: reinstall Debian package linux-image-$kver"

# Modules for 9p over virtio, for CAN, and tbf (can_bus_test fills a TX path with it); built-in
# ones simply do not appear in modules.dep.
wanted=(virtio_pci 9pnet_virtio 9p can can_raw vcan sch_tbf)
declare -A seen=()
order=()
modpath() { # module name -> path relative to $moddir, or empty if built in
  local n=$1 alt
  alt=${n//_/-}
  grep -E -o "^[^:]*/(${n}|${alt})\\.ko(\\.xz|\\.zst|\\.gz)?:" "$moddir/modules.dep" | head -1 | sed 's/:$//' || true
}
add_mod() { # rel path; dependencies first, as modprobe would load them
  local rel=$1 dep
  [[ -n "${seen[$rel]:-}" ]] && return 0
  seen[$rel]=1
  for dep in $(awk -v r="$rel:" '$1 == r { $1 = ""; print; exit }' "$moddir/modules.dep"); do
    add_mod "$dep"
  done
  order+=("$rel")
}
for n in "${wanted[@]}"; do
  rel=$(modpath "$n")
  if [[ -n "$rel" ]]; then
    add_mod "$rel"
  elif ! grep -qE "/(${n}|${n//_/-})\\.ko" "$moddir/modules.builtin" 2>/dev/null; then
    fail "kernel $kver has no module $n (neither in modules.dep nor built in)"
  fi
done

# ---------------------------------------------------------------- initramfs (cached)
initrd=$work_dir/initramfs-$kver.cpio.gz
key_file=$initrd.key
key=$( {
  echo "$kver"
  sha256sum "$self_dir/init.sh" "${BASH_SOURCE[0]}" "$busybox"
  for rel in "${order[@]}"; do stat -c '%n %s %Y' "$moddir/$rel"; done
} | sha256sum | cut -d' ' -f1)
if [[ ! -f "$initrd" || "$(cat "$key_file" 2>/dev/null)" != "$key" ]]; then
  echo "$prog: building initramfs for kernel $kver (${#order[@]} modules)"
  stage=$(mktemp -d "$work_dir/stage.XXXXXX")
  mkdir -p "$stage"/{bin,dev,proc,sys,mnt/host,lib/modules}
  cp "$busybox" "$stage/bin/busybox"
  cp "$self_dir/init.sh" "$stage/init"
  chmod 755 "$stage/init" "$stage/bin/busybox"
  : >"$stage/modules.order"
  for rel in "${order[@]}"; do
    base=${rel##*/}
    # busybox insmod takes plain .ko only; decompress here once.
    case "$base" in
      *.ko.xz) out=${base%.xz}; xz -dc "$moddir/$rel" >"$stage/lib/modules/$out" || fail "xz -d $rel (install xz-utils)" ;;
      *.ko.zst) out=${base%.zst}; zstd -qdc "$moddir/$rel" >"$stage/lib/modules/$out" || fail "zstd -d $rel (install zstd)" ;;
      *.ko.gz) out=${base%.gz}; gzip -dc "$moddir/$rel" >"$stage/lib/modules/$out" ;;
      *) out=$base; cp "$moddir/$rel" "$stage/lib/modules/$out" ;;
    esac
    echo "$out" >>"$stage/modules.order"
  done
  (cd "$stage" && find . -print0 | LC_ALL=C sort -z | cpio --null -o -H newc --quiet -R 0:0) |
    gzip -1 >"$initrd.tmp.$$"
  mv -f "$initrd.tmp.$$" "$initrd"
  echo "$key" >"$key_file"
  rm -rf "$stage"
fi

# ---------------------------------------------------------------- kernel image (cached)
# Under software emulation the guest needs ~15 s just to unpack an xz bzImage; booting the
# unpacked ELF through its PVH entry point skips that. Falls back to the bzImage.
boot_kernel=$kernel
if grep -q '^CONFIG_PVH=y' "/boot/config-$kver" 2>/dev/null; then
  vmlinux=$work_dir/vmlinux-$kver
  vkey=$(stat -c '%n %s %Y' "$kernel")
  if [[ ! -f "$vmlinux" || "$(cat "$vmlinux.key" 2>/dev/null)" != "$vkey" ]]; then
    rm -f "$vmlinux" "$vmlinux.key"
    tmp=$vmlinux.tmp.$$
    for fmt in 'xz:\xfd7zXZ\x00' 'zstd:\x28\xb5\x2f\xfd' 'gzip:\x1f\x8b\x08'; do
      tool=${fmt%%:*}
      command -v "$tool" >/dev/null || continue
      off=$(LC_ALL=C grep -obUaP "${fmt#*:}" "$kernel" 2>/dev/null | head -1 | cut -d: -f1 || true)
      [[ -n "$off" ]] || continue
      case "$tool" in
        xz) tail -c +$((off + 1)) "$kernel" | xz -dc --single-stream >"$tmp" 2>/dev/null || true ;;
        *) tail -c +$((off + 1)) "$kernel" | "$tool" -dc >"$tmp" 2>/dev/null || true ;;
      esac
      if [[ "$(head -c 4 "$tmp" 2>/dev/null | od -An -tx1 | tr -d ' \n')" == 7f454c46 ]]; then
        mv -f "$tmp" "$vmlinux"
        echo "$vkey" >"$vmlinux.key"
        break
      fi
    done
    rm -f "$tmp"
  fi
  [[ -f "$vmlinux" ]] && boot_kernel=$vmlinux
fi

# ---------------------------------------------------------------- run
# The guest gets no spaces from us: kernel command line words are split on whitespace.
[[ "$build_dir$work_dir$source_dir$PWD" != *[[:space:]]* ]] || fail "paths with whitespace are not supported: $build_dir"
run_dir=$(mktemp -d "$work_dir/run.XXXXXX")
cleanup_vm() {
  [[ -n "${qemu_pid:-}" ]] && kill "$qemu_pid" 2>/dev/null || true
  if [[ "${LLRR_VM_KEEP:-0}" != 1 ]]; then rm -rf "$run_dir"; fi
}
trap cleanup_vm EXIT
trap 'echo "$prog: interrupted" >&2; exit 130' INT TERM

squote() { local s=${1//\'/\'\\\'\'}; printf "'%s'" "$s"; }
{
  echo '#!/bin/sh'
  echo 'export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME=/tmp LANG=C.UTF-8'
  while IFS='=' read -r -d '' name value; do
    case "$name" in
      GTEST_*|CTEST_*|LLRR_*|ASAN_OPTIONS|UBSAN_OPTIONS|LSAN_OPTIONS) printf 'export %s=%s\n' "$name" "$(squote "$value")" ;;
    esac
  done < <(env -0)
  printf 'cd %s || exit 126\n' "$(squote "$PWD")"
  printf 'exec'
  for a in "$@"; do printf ' %s' "$(squote "$a")"; done
  printf '\n'
} >"$run_dir/cmd.sh"

bios=()
[[ -f /usr/share/qemu/qboot.rom ]] && bios=(-bios /usr/share/qemu/qboot.rom)
# mitigations=off: a throwaway test guest; it shaves seconds off an emulated boot.
base_append="console=ttyS0 panic=-1 quiet loglevel=3 rdinit=/init mitigations=off"

# boot_vm ACCEL TIMEOUT_S CONSOLE_FILE APPEND [QEMU ARGS...]: sets qemu_rc and elapsed.
boot_vm() {
  local accel=$1 limit=$2 con=$3 append=$4 t0 t1
  shift 4
  : >"$con"
  t0=$(date +%s.%N)
  timeout --kill-after=10 "$limit" "$qemu" \
    -machine "pc,accel=$accel" -cpu max -smp "${LLRR_VM_CPUS:-1}" -m "${LLRR_VM_MEM:-1024}" \
    -nodefaults -no-user-config -display none -no-reboot "${bios[@]}" \
    -kernel "$boot_kernel" -initrd "$initrd" -append "$base_append $append" \
    -chardev "file,id=con0,path=$con" -serial chardev:con0 \
    -device isa-debug-exit,iobase=0xf4,iosize=0x04 "$@" \
    </dev/null >"$run_dir/qemu.log" 2>&1 &
  qemu_pid=$!
  if [[ "${quiet_boot:-0}" != 1 ]]; then
    # Stream the guest console live (ctest -V, CI logs); tail stops once qemu is gone.
    tail -s 0.2 -n +1 -f --pid="$qemu_pid" "$con" | tr -d '\r' &
    tail_pid=$!
  fi
  set +e
  wait "$qemu_pid"
  qemu_rc=$?
  [[ -n "${tail_pid:-}" ]] && wait "$tail_pid"
  set -e
  qemu_pid=""
  tail_pid=""
  t1=$(date +%s.%N)
  elapsed=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')
}
result_of() { tr -d '\r' <"$1" | grep -E '^LLRR-VM-RESULT rc=[0-9]+$' | tail -1 || true; }

# A /dev/kvm that opens is not a KVM that runs: under nested virtualisation it can crawl
# so badly that the kernel never gets past its first lines. A short boot to the start of
# init decides, once per host boot (cached by boot_id).
accel=${LLRR_VM_ACCEL:-}
if [[ -z "$accel" ]]; then
  accel=tcg
  if [[ -r /dev/kvm && -w /dev/kvm ]]; then
    boot_id=$(cat /proc/sys/kernel/random/boot_id 2>/dev/null || echo unknown)
    probe_cache=$work_dir/kvm-probe-$boot_id
    if [[ -f "$probe_cache" ]]; then
      accel=$(cat "$probe_cache")
    else
      quiet_boot=1 boot_vm kvm "${LLRR_VM_KVM_PROBE_S:-15}" "$run_dir/probe.log" llrr.probe=1
      if [[ -n "$(result_of "$run_dir/probe.log")" ]]; then
        accel=kvm
        echo "$prog: KVM works here (probe booted in ${elapsed}s)"
      else
        echo "$prog: /dev/kvm present but unusable (probe got nowhere in ${elapsed}s); using software emulation"
      fi
      echo "$accel" >"$probe_cache"
    fi
  fi
fi

console=$run_dir/console.log
echo "$prog: booting $boot_kernel (accel $accel, timeout ${timeout_s}s): $*"
boot_vm "$accel" "$timeout_s" "$console" "llrr.build=$build_dir llrr.source=$source_dir llrr.run=$run_dir" \
  -virtfs "local,path=/,mount_tag=hostroot,security_model=none,readonly=on,multidevs=remap" \
  -virtfs "local,path=$source_dir,mount_tag=source,security_model=none,readonly=on,multidevs=remap" \
  -virtfs "local,path=$build_dir,mount_tag=build,security_model=none,multidevs=remap"
cp -f "$console" "$work_dir/last-console.log" 2>/dev/null || true

if [[ -s "$run_dir/qemu.log" ]]; then
  echo "$prog: qemu said:"
  sed 's/^/  /' "$run_dir/qemu.log"
fi
result=$(result_of "$console")
if [[ -z "$result" ]]; then
  if ((qemu_rc == 124 || qemu_rc == 137)); then
    fail "VM timed out after ${timeout_s}s without a result (console: $work_dir/last-console.log)"
  fi
  fail "VM stopped (qemu rc=$qemu_rc after ${elapsed}s) without a result line: kernel panic, init failure or qemu error (console: $work_dir/last-console.log)"
fi
rc=${result#LLRR-VM-RESULT rc=}
if ((qemu_rc != (((rc << 1) | 1) & 255))); then
  echo "$prog: note: qemu exit status $qemu_rc does not encode rc=$rc (isa-debug-exit not reached?)" >&2
fi
echo "$prog: VM run finished in ${elapsed}s, rc=$rc"
exit "$rc"
