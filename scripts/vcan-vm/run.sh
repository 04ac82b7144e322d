#!/usr/bin/env bash
# Run a HOST program, unchanged, inside a QEMU guest whose Linux kernel has SocketCAN, with the
# virtual CAN buses vcan0 and vcan1 up (this machine's own kernel has no CAN support at all).
#
# Usage: scripts/vcan-vm/run.sh [--timeout SECONDS] [--mem MB] [--] COMMAND [ARGS...]
#   --timeout  kill the guest after this many seconds (default 1800; exit status 124)
#   --mem      guest memory in MB (default 2048)
# As a cargo runner: CARGO_TARGET_X86_64_UNKNOWN_LINUX_GNU_RUNNER="/abs/path/scripts/vcan-vm/run.sh --"
#
# In the guest, COMMAND runs chrooted into the host's root (9p, read-only, under an overlay with a
# tmpfs upper layer: writes succeed but vanish with the guest), in the same working directory, with
# the git top-level of the current directory shared WRITABLE at the same path (results and logs
# written there reach the host), and with these host variables: PATH HOME LANG LANGUAGE TZ USER
# LOGNAME CI NO_COLOR TERM_COLOR VIRTUAL_ENV and every LC_*, HEXAPOD_*, CARGO_*, RUST*, PYTHON*,
# PYTEST*, PYENV* one. VCANVM_GUEST=1 is set as well. Stdin is /dev/null.
#
# COMMAND's stdout/stderr are streamed live to run.sh's stdout/stderr, and run.sh exits with
# COMMAND's exit status. Harness failures exit non-zero with one line "vcan-vm: ..." on stderr:
# 124 timeout, 125 kernel panic / boot or setup failure (2: wrong use of run.sh); the guest's
# console log is kept at build/vcan-vm/console.log.
#
# Debugging: VCANVM_CONSOLE=1 streams the guest console to stderr too, VCANVM_TIMING=1 prints
# where the time went, VCANVM_KEEP=1 keeps the per-run folder (its path is printed),
# VCANVM_KERNEL_ARGS adds to the kernel command line (e.g. ignore_loglevel).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="$(cd "$here/../.." && pwd)/build/vcan-vm"

usage() {
    sed -n '5,8s/^# \{0,1\}//p' "${BASH_SOURCE[0]}" >&2
}
# Wrong use of run.sh itself: exit status 2, as usual for command-line errors.
usage_error() { usage; echo "vcan-vm: $*" >&2; exit 2; }
die() { echo "vcan-vm: $*" >&2; exit 125; }

timeout_s=1800
mem_mb=2048
while (($#)); do
    case "$1" in
        --timeout|--mem)
            (($# >= 2)) || usage_error "$1 needs a value"
            [[ "$2" =~ ^[1-9][0-9]*$ ]] || usage_error "$1 takes a positive whole number, not '$2'"
            if [[ "$1" == --timeout ]]; then timeout_s="$2"; else mem_mb="$2"; fi
            shift 2 ;;
        --timeout=*|--mem=*)
            v="${1#*=}"
            [[ "$v" =~ ^[1-9][0-9]*$ ]] || usage_error "${1%%=*} takes a positive whole number, not '$v'"
            if [[ "$1" == --timeout=* ]]; then timeout_s="$v"; else mem_mb="$v"; fi
            shift ;;
        -h|--help) usage; exit 0 ;;
        --) shift; break ;;
        -*) usage_error "unknown option '$1' (put the command after '--')" ;;
        *) break ;;
    esac
done
(($#)) || usage_error "no command given"

t_start="$EPOCHREALTIME"

# Kernel and initramfs (quick and silent when already done).
"$here/setup.sh" || die "setup.sh failed"
kernel="$(cat "$build/boot-kernel")"
if [[ "$(basename "$kernel")" != vmlinux-* ]]; then
    # setup.sh could not extract the uncompressed vmlinux (it said so loudly then); say it again
    # at every run, since every boot pays for it.
    echo "vcan-vm: notice: booting the compressed $(basename "$kernel") (no extracted vmlinux; setup.sh --force retries): boots take ~5 s longer" >&2
fi
initrd="$build/initramfs.cpio"

# --- per-run folder: everything of this run, so that several runs can go on at once ----------
tmp_root="${TMPDIR:-/tmp}"
# A run.sh killed with SIGKILL could not remove its folder: remove those whose run.sh is gone.
for d in "$tmp_root"/vcan-vm.*; do
    [[ -f "$d/pid" ]] || continue
    if ! kill -0 "$(cat "$d/pid")" 2>/dev/null; then rm -rf "$d"; fi
done
run="$(mktemp -d "$tmp_root/vcan-vm.XXXXXX")"
echo "$$" > "$run/pid"
qpid=""
tail_pids=()
# shellcheck disable=SC2317  # called by the EXIT trap
cleanup() {
    # Only our own processes, by pid: the qemu watchdog (timeout) and the tails.
    if [[ -n "$qpid" ]] && kill -0 "$qpid" 2>/dev/null; then
        kill -TERM "$qpid" 2>/dev/null || true
        wait "$qpid" 2>/dev/null || true
    fi
    local p
    for p in "${tail_pids[@]}"; do kill "$p" 2>/dev/null || true; done
    if [[ "${VCANVM_KEEP:-}" == 1 ]]; then
        echo "vcan-vm: kept the per-run folder $run" >&2
    else
        rm -rf "$run"
    fi
}
trap cleanup EXIT
trap 'echo "vcan-vm: interrupted, stopping the guest" >&2; exit 130' INT
trap 'echo "vcan-vm: terminated, stopping the guest" >&2; exit 143' TERM HUP

# POSIX single-quoting, understood by both the guest's busybox sh and the host's /bin/sh:
# a'b -> 'a'\''b'. Safe for any byte string without NUL (newlines included).
shq() { printf "'%s'" "${1//\'/\'\\\'\'}"; }

# The writable share: the git top-level of the current directory (the directory itself outside
# a repository). It is mounted at the same path in the guest.
cwd="$(pwd -P)"
if share="$(git -C "$cwd" rev-parse --show-toplevel 2>/dev/null)"; then
    :
else
    share="$cwd"
    echo "vcan-vm: notice: $cwd is not in a git repository; sharing it (writable) instead" >&2
fi
if [[ "$share" == / ]]; then
    echo "vcan-vm: notice: refusing to share / writable; the guest sees the host only read-only" >&2
    share=""
fi
echo "VCANVM_SHARE=$(shq "$share")" > "$run/config"

# The environment passed through (see the header). compgen -e lists the exported names.
{
    while IFS= read -r name; do
        case "$name" in
            PATH|HOME|LANG|LANGUAGE|TZ|USER|LOGNAME|CI|NO_COLOR|TERM_COLOR|VIRTUAL_ENV|\
            LC_*|HEXAPOD_*|CARGO_*|RUST*|PYTHON*|PYTEST*|PYENV*)
                printf 'export %s=%s\n' "$name" "$(shq "${!name}")" ;;
        esac
    done < <(compgen -e)
    echo "export VCANVM_GUEST=1"
} > "$run/env"

{
    echo "vcanvm_cwd=$(shq "$cwd")"
    printf 'set --'
    for a in "$@"; do printf ' %s' "$(shq "$a")"; done
    echo
} > "$run/cmd"
cp "$here/guest-run.sh" "$run/guest-run.sh"

# Serial output files, created empty before the tails open them (QEMU appends).
: > "$run/console.log"
: > "$run/stdout"
: > "$run/stderr"

# QEMU's option syntax needs ',' in a value written as ',,'.
qe() { printf '%s' "${1//,/,,}"; }

qemu=(
    qemu-system-x86_64
    -nodefaults -no-user-config -display none -monitor none
    # KVM does not work on these machines; TCG with one vCPU (two made CAN round trips ~25x slower).
    -accel tcg -cpu max -smp 1 -m "$mem_mb"
    # No network device at all: the guest needs only lo and the vcan buses.
    -nic none
    # The guest reboots when it is done (and on panic: panic=-1); -no-reboot turns that into an exit.
    -no-reboot
    -kernel "$kernel" -initrd "$initrd"
    -append "console=ttyS0 quiet panic=-1 ${VCANVM_KERNEL_ARGS:-}"
    # ttyS0: console, ttyS1: the command's stdout, ttyS2: its stderr.
    -chardev "file,id=con,append=on,path=$(qe "$run/console.log")" -serial chardev:con
    -chardev "file,id=out,append=on,path=$(qe "$run/stdout")" -serial chardev:out
    -chardev "file,id=err,append=on,path=$(qe "$run/stderr")" -serial chardev:err
    # The host's root, read-only. multidevs=remap: / spans several host file systems, whose inode
    # numbers would otherwise collide in the guest.
    -fsdev "local,id=hostroot,path=/,security_model=none,readonly=on,multidevs=remap"
    -device "virtio-9p-pci,fsdev=hostroot,mount_tag=hostroot"
    # The per-run folder (config, env, cmd, guest-run.sh in; rc out).
    -fsdev "local,id=vmrun,path=$(qe "$run"),security_model=none"
    -device "virtio-9p-pci,fsdev=vmrun,mount_tag=vmrun"
)
if [[ -n "$share" ]]; then
    qemu+=(
        -fsdev "local,id=share,path=$(qe "$share"),security_model=none,multidevs=remap"
        -device "virtio-9p-pci,fsdev=share,mount_tag=share"
    )
fi

# timeout(1) is the watchdog: TERM after --timeout seconds, KILL 5 s later if QEMU lingers.
# setpriv --pdeathsig: if run.sh itself is killed (even with SIGKILL), timeout gets TERM and passes
# it on to QEMU, so no guest is left running.
setpriv --pdeathsig TERM -- timeout --kill-after=5 "$timeout_s" "${qemu[@]}" < /dev/null &
qpid=$!
t_qemu="$EPOCHREALTIME"

# Live streaming: tail follows the serial files (inotify, so without delay) until QEMU's watchdog
# process ends, then reads what is left and exits.
tail ---disable-inotify -q -s 0.1 -n +1 -f --pid="$qpid" "$run/stdout" &
tail_pids+=($!)
tail ---disable-inotify -q -s 0.1 -n +1 -f --pid="$qpid" "$run/stderr" >&2 &
tail_pids+=($!)
if [[ "${VCANVM_CONSOLE:-}" == 1 ]]; then
    tail ---disable-inotify -q -s 0.1 -n +1 -f --pid="$qpid" "$run/console.log" >&2 &
    tail_pids+=($!)
fi

qstatus=0
wait "$qpid" || qstatus=$?
qpid=""
t_end="$EPOCHREALTIME"
# The tails end by themselves once QEMU is gone; wait so that all output is out before we exit.
for p in "${tail_pids[@]}"; do wait "$p" || true; done
tail_pids=()

# Keep the console log of the latest run (renamed into place: runs may end at the same time).
cp "$run/console.log" "$build/console.log.$$" && mv "$build/console.log.$$" "$build/console.log"
console="$build/console.log"

if [[ "${VCANVM_TIMING:-}" == 1 ]]; then
    start_up="$(sed -n 's/^VCANVM-START uptime=\([0-9.]*\).*/\1/p' "$run/console.log")"
    end_up="$(sed -n 's/^VCANVM-END rc=[0-9]* uptime=\([0-9.]*\).*/\1/p' "$run/console.log")"
    awk -v a="$t_start" -v q="$t_qemu" -v e="$t_end" -v s="${start_up:-nan}" -v f="${end_up:-nan}" 'BEGIN {
        printf "vcan-vm: timing: setup %.2f s, qemu ran %.2f s; guest uptime at command start %s s, at end %s s\n",
               q - a, e - q, s, f }' >&2
fi

if [[ -f "$run/rc" ]]; then
    rc="$(cat "$run/rc")"
    [[ "$rc" =~ ^[0-9]+$ ]] || die "the guest wrote a bad exit status '$rc' (console: $console)"
    exit "$rc"
fi

# No exit status: say what happened, in one line.
if ((qstatus == 124 || qstatus == 137)); then
    echo "vcan-vm: TIMEOUT: no result after ${timeout_s} s (the command ran too long or the guest hung); qemu killed (console: $console)" >&2
    exit 124
fi
panic="$(grep -a -m1 'Kernel panic' "$run/console.log" | tr -d '\r' || true)"
if [[ -n "$panic" ]]; then
    die "guest kernel panic: ${panic#*] } (console: $console)"
fi
err="$(grep -a -m1 '^VCANVM-ERROR: ' "$run/console.log" | tr -d '\r' || true)"
if [[ -n "$err" ]]; then
    die "guest setup failed: ${err#VCANVM-ERROR: } (console: $console)"
fi
if grep -aq '^VCANVM-START' "$run/console.log"; then
    die "the guest ended while the command was running, without an exit status (qemu status $qstatus; console: $console)"
fi
die "boot failure: qemu exited (status $qstatus) before the command started (console: $console)"
