#!/usr/bin/env bash
# Smoke test of the vcan guest: boots it once (run.sh) and, inside it, checks
#   1. vcan0 and vcan1 exist, are up, and have the CAN FD MTU (72),
#   2. candump sees a classic frame (123#DEADBEEF) and a 64-byte CAN FD frame (456##1...) sent
#      with cansend,
#   3. python-can (the repository's .venv) moves a classic and a CAN FD frame between two
#      can.Bus(interface="socketcan", channel="vcan0") objects.
# Prints PASS or FAIL (and "N passed, N failed"); exits non-zero on failure.
# The .venv is made with scripts/bootstrap.sh first when it is missing or lacks python-can.
#
# Usage: scripts/vcan-vm/smoke.sh            (the guest part: smoke.sh --in-guest PYTHON)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"

# 64 data bytes 00 01 .. 3F, as cansend wants them and as candump -L prints them.
fd_hex="$(for i in $(seq 0 63); do printf '%02X' "$i"; done)"

in_guest() {
    local py="$1" passed=0 failed=0 tmp
    tmp="$(mktemp -d)"
    ok() { echo "  ok   $*"; passed=$((passed + 1)); }
    bad() { echo "  FAIL $*"; failed=$((failed + 1)); }

    echo "--- ip -details link show vcan0"
    local link
    link="$(ip -details link show vcan0 2>&1)" || true
    echo "$link"
    if [[ "$link" == *"vcan0: <"*",UP,"* && "$link" == *"mtu 72 "* && "$link" == *"link/can"* ]]; then
        ok "vcan0 is up, CAN, MTU 72"
    else
        bad "vcan0 is not an up CAN device with MTU 72"
    fi
    if ip link show vcan1 2>/dev/null | grep -q 'vcan1: <.*,UP,'; then
        ok "vcan1 is up"
    else
        bad "vcan1 is missing or down"
    fi

    echo "--- candump + cansend"
    timeout 20 candump -L -n 2 vcan0 > "$tmp/dump" 2>&1 &
    local dump_pid=$! i
    # Send only once candump's socket is registered (it shows up in the kernel's receive list),
    # instead of sleeping for a guessed time.
    for i in $(seq 100); do
        grep -q vcan0 /proc/net/can/rcvlist_all 2>/dev/null && break
        sleep 0.1
    done
    cansend vcan0 123#DEADBEEF || bad "cansend classic"
    cansend vcan0 "456##1$fd_hex" || bad "cansend FD"
    wait "$dump_pid" || bad "candump did not get two frames (exit $?)"
    cat "$tmp/dump"
    if grep -q ' vcan0 123#DEADBEEF$' "$tmp/dump"; then ok "classic frame dumped"; else bad "classic frame not in the dump"; fi
    # The flags nibble after "##" is what the kernel hands back: 1 (BRS), or 5 on kernels that
    # also set CANFD_FDF (0x04) on received FD frames, as 6.1 does.
    if grep -Eq " vcan0 456##[15]$fd_hex\$" "$tmp/dump"; then ok "CAN FD frame dumped"; else bad "CAN FD frame not in the dump"; fi

    echo "--- python-can ($py)"
    if "$py" - <<'EOF'
import time
import can

t0 = time.monotonic()
with can.Bus(interface="socketcan", channel="vcan0", fd=True) as tx, \
     can.Bus(interface="socketcan", channel="vcan0", fd=True) as rx:
    classic = can.Message(arbitration_id=0x123, data=bytes.fromhex("DEADBEEF"), is_extended_id=False)
    fd = can.Message(arbitration_id=0x456, data=bytes(range(64)), is_fd=True, bitrate_switch=True,
                     is_extended_id=False)
    for sent in (classic, fd):
        tx.send(sent)
        got = rx.recv(timeout=10)
        assert got is not None, f"no frame received for {sent}"
        assert got.arbitration_id == sent.arbitration_id, got
        assert bytes(got.data) == bytes(sent.data), got
        assert got.is_fd == sent.is_fd, got
        print(f"  python-can received {got}")
print(f"  python-can {can.__version__}: round trip in {time.monotonic() - t0:.3f} s")
EOF
    then
        ok "python-can classic + FD round trip"
    else
        bad "python-can round trip"
    fi

    rm -rf "$tmp"
    echo "smoke: $passed passed, $failed failed"
    ((failed == 0))
}

if [[ "${1:-}" == --in-guest ]]; then
    in_guest "$2"
    exit
fi

# --- host side --------------------------------------------------------------------------------
py="$repo/.venv/bin/python"
if [[ ! -x "$py" ]] || ! "$py" -c "import can" 2>/dev/null; then
    echo "smoke: $repo/.venv has no python-can; running scripts/bootstrap.sh" >&2
    "$repo/scripts/bootstrap.sh" || { echo "smoke: FAIL (scripts/bootstrap.sh failed)"; exit 1; }
fi

rc=0
"$here/run.sh" --timeout 600 -- bash "$here/smoke.sh" --in-guest "$py" || rc=$?
if ((rc == 0)); then
    echo "smoke: PASS"
else
    echo "smoke: FAIL (exit status $rc)"
fi
exit "$rc"
