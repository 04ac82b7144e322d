#!/bin/busybox sh
# shellcheck shell=sh
# PID 1 of the vcan guest (copied into the initramfs as /init by setup.sh; runs under busybox sh).
#
# It loads the modules, mounts the host's root (9p, read-only) under a tmpfs-backed overlay,
# mounts the writable share and the per-run folder, creates vcan0 and vcan1, then chroots into
# the host's root and runs the host program given to run.sh. Its stdout and stderr go through
# FIFOs to the serial ports ttyS1 and ttyS2, which QEMU writes to files that run.sh streams.
# The exit status is written to the per-run folder (rc), then the guest reboots, which makes
# QEMU (-no-reboot) exit.
#
# Console (ttyS0) lines starting with "VCANVM" are read by run.sh:
#   VCANVM-ERROR: <what>        setup failed; run.sh prints it and exits non-zero
#   VCANVM-START uptime=<s>     the command starts (seconds since the kernel started)
#   VCANVM-END rc=<n> uptime=<s>

/bin/busybox --install -s /bin
export PATH=/bin
umask 022

fail() {
    echo "VCANVM-ERROR: $*"
    sync
    reboot -f
    sleep 10
}

# The options shared by the 9p mounts; msize 512000 = large reads over virtio (shared notes).
p9="trans=virtio,version=9p2000.L,msize=512000"

mount -t proc proc /proc || fail "mount /proc"
mount -t sysfs sys /sys || fail "mount /sys"
mount -t devtmpfs dev /dev || fail "mount /dev"

# No modules.dep and no modprobe here: insmod each one, in an order where dependencies come first
# (setup.sh checked it against each module's depends= field).
while read -r m; do
    insmod "/lib/modules/$m.ko" || fail "insmod $m"
done < /modules.order

# The per-run folder of run.sh (config, env, cmd, guest-run.sh; rc is written back into it).
mkdir -p /vmrun
mount -t 9p -o "$p9" vmrun /vmrun || fail "mount the per-run 9p share"
# config defines VCANVM_SHARE: the host folder shared writable at the same path ('' for none).
VCANVM_SHARE=
# shellcheck source=/dev/null
. /vmrun/config || fail "read /vmrun/config"

# Root: the host's / read-only (9p) as the lower layer of an overlay whose upper layer is a tmpfs,
# so that programs may write anywhere (e.g. caches under $HOME); those writes die with the guest.
mkdir -p /mnt/lower /mnt/rw /mnt/root
# cache=loose on this read-only layer: the guest caches what it read (Python imports ~15% faster);
# host files changed while the guest runs may then be seen late. The writable share below keeps
# the default cache=none, so that what either side writes is seen by the other at once.
mount -t 9p -o "$p9,ro,cache=loose" hostroot /mnt/lower || fail "mount the host root (9p)"
mount -t tmpfs -o mode=755 rw /mnt/rw || fail "mount tmpfs /mnt/rw"
mkdir -p /mnt/rw/upper /mnt/rw/work
mount -t overlay overlay -o lowerdir=/mnt/lower,upperdir=/mnt/rw/upper,workdir=/mnt/rw/work /mnt/root \
    || fail "mount the overlay root"

r=/mnt/root
mount -t proc proc "$r/proc" || fail "mount proc in the root"
mount -t sysfs sys "$r/sys" || fail "mount sys in the root"
mount -t devtmpfs dev "$r/dev" || fail "mount dev in the root"
mkdir -p "$r/dev/pts" "$r/dev/shm"
mount -t devpts -o gid=5,mode=620,ptmxmode=666 devpts "$r/dev/pts" || fail "mount devpts in the root"
mount -t tmpfs -o mode=1777 shm "$r/dev/shm" || fail "mount /dev/shm in the root"
mount -t tmpfs -o mode=1777 tmp "$r/tmp" || fail "mount /tmp in the root"
# The writable share comes after /tmp, so that a repository under /tmp is not hidden by the tmpfs.
if [ -n "$VCANVM_SHARE" ]; then
    mkdir -p "$r$VCANVM_SHARE" || fail "mkdir $VCANVM_SHARE"
    mount -t 9p -o "$p9" share "$r$VCANVM_SHARE" || fail "mount the writable share at $VCANVM_SHARE"
fi
mkdir -p "$r/run/vcanvm" || fail "mkdir /run/vcanvm"
mount -o bind /vmrun "$r/run/vcanvm" || fail "bind /vmrun to /run/vcanvm"

# Network: loopback and the two virtual CAN buses (MTU 72: CAN FD frames fit).
hostname vcan-vm
ip link set lo up || fail "ip link set lo up"
for bus in vcan0 vcan1; do
    ip link add dev "$bus" type vcan || fail "ip link add dev $bus type vcan"
    ip link set up "$bus" || fail "ip link set up $bus"
done

# The serial ports carry bytes as they are: no echo, no \n -> \r\n.
stty -F /dev/ttyS1 raw -echo -onlcr || fail "stty ttyS1"
stty -F /dev/ttyS2 raw -echo -onlcr || fail "stty ttyS2"
# The command writes into FIFOs, not to the serial ports directly: its stdout/stderr then are
# pipes, as they are for a program run by cargo or CI on the host, not terminals (which would
# turn on colours and line buffering).
mkfifo /out.fifo /err.fifo
cat /out.fifo > /dev/ttyS1 &
cat_out=$!
cat /err.fifo > /dev/ttyS2 &
cat_err=$!

echo "VCANVM-START uptime=$(cut -d' ' -f1 /proc/uptime)"
# env -i: the command sees only the variables run.sh passed (guest-run.sh sources them).
env -i /bin/chroot "$r" /bin/sh /run/vcanvm/guest-run.sh < /dev/null > /out.fifo 2> /err.fifo
rc=$?

# Let the relays drain. A background process that the command left running keeps the FIFOs open:
# do not wait for it longer than ~2 s (the guest is about to end anyway).
i=0
while [ $i -lt 20 ] && { kill -0 "$cat_out" 2>/dev/null || kill -0 "$cat_err" 2>/dev/null; }; do
    sleep 0.1
    i=$((i + 1))
done
if [ $i -ge 20 ]; then
    echo "VCANVM: processes left running by the command still hold its stdout/stderr; not waiting for them"
fi

# Written then renamed: run.sh never sees a half-written file.
if ! { echo "$rc" > /vmrun/rc.tmp && mv /vmrun/rc.tmp /vmrun/rc; }; then
    fail "write the exit status to /vmrun/rc"
fi
echo "VCANVM-END rc=$rc uptime=$(cut -d' ' -f1 /proc/uptime)"
sync
reboot -f
sleep 10
