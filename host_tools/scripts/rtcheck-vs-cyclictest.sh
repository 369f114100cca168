#!/usr/bin/env bash
# Runs llrr-rtcheck and then cyclictest (Debian rt-tests) with the same rate, priority, CPU
# and duration, and prints their wake-up latency percentiles side by side. Both measure the
# time from a thread's absolute-time deadline (clock_nanosleep on CLOCK_MONOTONIC) to its
# wake-up; llrr-rtcheck through the control loop's own pacing and real-time thread.
# Usage: rtcheck-vs-cyclictest.sh [--rtcheck PATH] [--rate-hz R] [--duration S] [--priority P] [--cpu N]
set -euo pipefail
rtcheck=build/ci/bin/llrr-rtcheck rate=1000 duration=10 priority=80 cpu=0
while (($#)); do
  case "$1" in
    --rtcheck) rtcheck=$2 ;; --rate-hz) rate=$2 ;; --duration) duration=$2 ;;
    --priority) priority=$2 ;; --cpu) cpu=$2 ;;
    *) echo "rtcheck-vs-cyclictest: unknown argument '$1'" >&2; exit 1 ;;
  esac
  shift 2
done
command -v cyclictest >/dev/null || { echo "rtcheck-vs-cyclictest: cyclictest not found (apt install rt-tests)" >&2; exit 1; }
interval_us=$(awk -v r="$rate" 'BEGIN { printf "%d", 1e6 / r + 0.5 }')
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$rtcheck" --rate-hz "$rate" --duration "$duration" --priority "$priority" --cpu "$cpu" > "$out/rtcheck.txt" || true
cyclictest -m -p "$priority" -i "$interval_us" -D "$duration" -a "$cpu" -t 1 -q -h 20000 > "$out/cyclictest.txt"
# Percentiles from cyclictest's 1 us histogram (lines "LATENCY_US COUNT"; overflows beyond 20 ms).
ct=$(awk '
  /^# Total:/ { total = $3 + 0 }
  /^# Max Latencies:/ { max = $4 + 0 }
  /^[0-9]+ [0-9]+$/ { n[$1 + 0] = $2 + 0; if ($1 + 0 > top) top = $1 + 0 }
  END {
    split("0.5 0.99 0.999", ps, " "); seen = 0; k = 1
    for (us = 0; us <= top && k <= 3; us++) {
      seen += n[us]
      while (k <= 3 && seen >= ps[k] * total) { v[k] = us; k++ }
    }
    for (; k <= 3; k++) v[k] = max
    printf "p50 %d us, p99 %d us, p99.9 %d us, max %d us (%d samples)", v[1], v[2], v[3], max, total
  }' "$out/cyclictest.txt")
echo "same machine, ${rate} Hz, SCHED_FIFO ${priority}, CPU ${cpu}, ${duration} s each, one after the other:"
echo "  llrr-rtcheck: $(grep 'wake-up latency' "$out/rtcheck.txt" | sed 's/^ *wake-up latency: //'); $(grep 'overruns:' "$out/rtcheck.txt" | sed 's/^ *//')"
echo "  cyclictest:   $ct"
grep -E "warning|PASS|FAIL" "$out/rtcheck.txt" | sed 's/^ */  llrr-rtcheck /'
