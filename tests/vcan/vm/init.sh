#!/bin/busybox sh
# PID 1 of the SocketCAN bench VM (packed into the initramfs by run-in-vm.sh).
# It only prepares the guest: the programs under test come from the host's own root,
# shared read-only over 9p, so the VM runs exactly the binaries the host built.
#
# Kernel command line inputs: llrr.build=<host build dir>  llrr.run=<host run dir>
# Output contract: the last console line "LLRR-VM-RESULT rc=<n>", then exit via isa-debug-exit.

/bin/busybox mkdir -p /proc /sys /dev /bin /sbin /mnt/host
/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev
exec </dev/console >/dev/console 2>&1
up() { cut -d' ' -f1 /proc/uptime; }

# The host waits for this exact line; the debug-exit port makes qemu stop right away,
# with poweroff only as a fallback (the host then still has the line).
finish() {
  rc=$1
  sync
  echo "LLRR-VM-RESULT rc=${rc}"
  printf "\\$(printf '%03o' $((rc & 255)))" | dd of=/dev/port bs=1 seek=244 count=1 2>/dev/null
  poweroff -f
  sleep 5
}
die() {
  echo "llrr-vm-init: $*"
  finish 125
}

# A KVM probe only needs proof that the guest got this far, quickly.
grep -q 'llrr.probe=1' /proc/cmdline && finish 0

for m in $(cat /modules.order); do
  insmod "/lib/modules/$m" || die "insmod $m failed"
done

BUILD=""
SOURCE=""
RUN=""
for arg in $(cat /proc/cmdline); do
  case "$arg" in
    llrr.build=*) BUILD="${arg#llrr.build=}" ;;
    llrr.source=*) SOURCE="${arg#llrr.source=}" ;;
    llrr.run=*) RUN="${arg#llrr.run=}" ;;
  esac
done
[ -n "$BUILD" ] && [ -n "$RUN" ] || die "llrr.build= or llrr.run= missing on the kernel command line"

# msize: bigger 9p messages cut round trips, which dominate under software emulation.
# cache=loose on the read-only root: binaries and libraries are paged in once.
H=/mnt/host
mount -t 9p -o trans=virtio,version=9p2000.L,msize=512000,ro,cache=loose hostroot $H ||
  die "cannot mount the host root over 9p"
mount -t proc proc $H/proc
mount -t sysfs sysfs $H/sys
mount -t devtmpfs devtmpfs $H/dev
mkdir -p $H/dev/pts $H/dev/shm
mount -t devpts devpts $H/dev/pts
mount -t tmpfs tmpfs $H/dev/shm
mount -t tmpfs tmpfs $H/tmp
mount -t tmpfs tmpfs $H/run
# The source and build dirs may live under one of the tmpfs just mounted (a CI clone in
# /tmp): mount them again, source first since the build dir is often inside it.
if [ -n "$SOURCE" ]; then
  mkdir -p "$H$SOURCE" 2>/dev/null
  mount -t 9p -o trans=virtio,version=9p2000.L,msize=512000,ro,cache=loose source "$H$SOURCE" ||
    die "cannot mount the source dir $SOURCE over 9p"
fi
mkdir -p "$H$BUILD" 2>/dev/null
mount -t 9p -o trans=virtio,version=9p2000.L,msize=512000 build "$H$BUILD" ||
  die "cannot mount the build dir $BUILD over 9p"
[ -f "$H$RUN/cmd.sh" ] || die "$RUN/cmd.sh not found in the guest"

ip link set lo up
for ifc in vcan0 vcan1; do
  # busybox ip passes "type" through as the link kind; iproute2 from the host root is
  # the fallback for a busybox build that lacks it.
  ip link add "$ifc" type vcan 2>/dev/null ||
    chroot $H ip link add dev "$ifc" type vcan ||
    die "cannot create $ifc"
  ip link set "$ifc" mtu 16 up || die "cannot raise $ifc"
done

# vcan has no flow control: a burst larger than the socket buffer is dropped silently,
# so give sockets room for tens of thousands of frames.
echo 33554432 >/proc/sys/net/core/rmem_max
echo 33554432 >/proc/sys/net/core/rmem_default
echo 33554432 >/proc/sys/net/core/wmem_max
echo 4194304 >/proc/sys/net/core/wmem_default
echo 10000 >/proc/sys/net/core/netdev_max_backlog

echo "llrr-vm-init: kernel $(uname -r), vcan0/vcan1 up after $(up)s of guest uptime, running $RUN/cmd.sh"
chroot $H /bin/sh "$RUN/cmd.sh"
rc=$?
echo "llrr-vm-init: command done at $(up)s of guest uptime"
finish $rc
