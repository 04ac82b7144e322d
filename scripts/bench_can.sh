#!/usr/bin/env bash
# Lockstep cycles per second of the two hexapod bridge roles over vcan0. Run where vcan0 exists:
# `make bench` runs it inside the QEMU guest (scripts/vcan-vm/run.sh), so the figures printed are
# of an EMULATED machine (TCG, about 90x slower than the host for floating-point work).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bridge="$repo/target/release/can-bridge"
fmu="$repo/build/fmu"
bus="${HEXAPOD_VCAN:-vcan0}"
[[ -e "/sys/class/net/$bus" ]] || { echo "bench_can: no $bus (run through scripts/vcan-vm/run.sh)" >&2; exit 1; }
out="$(mktemp -d)"
where="$([[ -n "${VCANVM_GUEST:-}" ]] && echo "measured in an emulated QEMU guest (TCG, 1 vCPU)" || echo "measured on this machine")"
run() { # name, duration, plant physics.step (s), extra args of both roles...
    local name="$1" dur="$2" step="$3"; shift 3
    "$bridge" robot --fmu "$fmu/HexapodPlant.fmu" --bus "$bus" --mode lockstep --duration "$dur" \
        --summary "$out/r.json" "$@" --set terrain.bump.enabled=false --set "physics.step=$step" 2>"$out/r.err" &
    local r=$!
    "$bridge" controller --fmu "$fmu/HexapodController.fmu" --bus "$bus" --mode lockstep --duration "$dur" \
        --summary "$out/c.json" "$@" 2>"$out/c.err" || { cat "$out/c.err" >&2; exit 1; }
    wait "$r" || { cat "$out/r.err" >&2; exit 1; }
    python3 - "$out/r.json" "$name" "$where" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"lockstep over vcan, {sys.argv[2]}: {s['cycles']} cycles in {s['wall_time_s']:.2f} s = "
      f"{s['cycles'] / s['wall_time_s']:.0f} cycles/s ({sys.argv[3]})")
PY
}
run "classic CAN, 19 frames/cycle, plant physics.step 1 ms (the default)" 5 0.001
run "classic CAN, 19 frames/cycle, plant physics.step 0.5 ms (the default until 2026-12-25)" 5 0.0005
run "classic CAN, 19 frames/cycle, plant physics.step 5 ms" 5 0.005
run "classic CAN, 19 frames/cycle, plant physics.step 10 ms" 5 0.01
run "CAN FD, 3 frames/cycle, 1 ms period, plant physics.step 1 ms" 0.5 0.001 --fd --period 0.001
rm -rf "$out"
