#!/usr/bin/env bash
# Haptic loop timing on loopback, a simulated device against the analytic server end
# (partus-bridge-peer), models at 1 kHz and states at 1 kHz:
#   haptic.servo_jitter_us.p99      how late the servo's 1 kHz wake-ups were (99th percentile)
#   haptic.servo_jitter_us.p50
#   haptic.rtt_ms.p50, .p99         device -> server -> device: a state's time stamp as echoed
#                                   back in the model computed from it (includes waiting for the
#                                   next 1 ms state send and the next 1 ms simulation tick)
set -euo pipefail
build=${PARTUS_BUILD:-$PWD/build}
dir=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$dir"' EXIT
seconds=${HAPTIC_BENCH_SECONDS:-8}
cat >"$dir/hold.txt" <<SCRIPT
mode path
key 0 0 0 0
key 0.5 0.01 0 0
key $seconds 0.01 0 0
tail 0
SCRIPT
run() { # $1: model rate (Hz), $2: stats file
  "$build/partus-bridge-peer" --socket "$dir/s.sock" --token bench --model spring --k 300 --rate "$1" \
    --duration $((seconds + 5)) 2>/dev/null &
  local peer=$!
  for _ in $(seq 100); do [ -S "$dir/s.sock" ] && break; sleep 0.05; done
  "$build/partus-bridge" --socket "$dir/s.sock" --token bench --device "sim:$dir/hold.txt" \
    --state-rate 1000 --stats "$2" --exit-when-done 2>/dev/null
  kill "$peer"; wait "$peer" 2>/dev/null || true
  rm -f "$dir/s.sock"
}
run 1000 "$dir/stats.txt"
key() { awk -v k="$1" '$1 == k { print $2 }' "$2"; }
echo "haptic.servo_jitter_us.p50 $(key bridge.d0.servo_late_us.p50 "$dir/stats.txt")"
echo "haptic.servo_jitter_us.p99 $(key bridge.d0.servo_late_us.p99 "$dir/stats.txt")"
echo "haptic.rtt_ms.p50 $(key link.rtt_ms.p50 "$dir/stats.txt")"
echo "haptic.rtt_ms.p99 $(key link.rtt_ms.p99 "$dir/stats.txt")"
