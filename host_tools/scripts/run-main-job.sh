#!/usr/bin/env bash
# The README's main job: every llrr-sim scenario of the paper into one output folder,
# a summary line each, and where the plots are.
#   host_tools/scripts/run-main-job.sh [OUT_DIR]      (default: <repo>/out)
#   LLRR_BIN_DIR=build/debug/bin host_tools/scripts/run-main-job.sh
# Binaries come from build/main-job/bin (`cmake --workflow --preset main-job`: only the
# programs this job runs), else build/release/bin, unless LLRR_BIN_DIR says otherwise.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
default_bin="$repo/build/main-job/bin"
[[ -x $default_bin/llrr-sim ]] || default_bin="$repo/build/release/bin"
bin_dir="${LLRR_BIN_DIR:-$default_bin}"
out_dir="${1:-$repo/out}"

llrr_sim="$bin_dir/llrr-sim"
if [[ ! -x "$llrr_sim" ]]; then
  echo "run-main-job: $llrr_sim not found; build first: cmake --workflow --preset main-job" >&2
  echo "  (or point LLRR_BIN_DIR at another build's bin/ folder)" >&2
  exit 1
fi
mkdir -p "$out_dir"
out_dir="$(cd "$out_dir" && pwd)"

echo "== llrr-sim scenarios (Gam et al., section 3) -> $out_dir"
plots=()
for scenario in paper-fig4 paper-fig5-horizontal paper-fig5-hanging passive; do
  "$llrr_sim" run --scenario "$scenario" --out "$out_dir"
  plots+=("$out_dir/$scenario.png")
done
echo "== plots:"
printf '   %s\n' "${plots[@]}"

# --- later sessions (firmware, ...) are appended below this line ---

# --- firmware sessions --------------------------------------------------------------------
# A default session through the firmware: cpm-knee with computed torque on the sim board
# (virtual time, plant backend in the world boards/sim/worlds/nominal.yaml: the reference
# patient's leg, drive counters from 0, joint sensors), then the gait cycle at the 70 % of
# its amplitude that the paper's drives carry with that leg (the full gait is refused).
llrr_firmware="$bin_dir/llrr-firmware"
if [[ ! -x "$llrr_firmware" ]]; then
  echo "run-main-job: $llrr_firmware not found; build first: cmake --workflow --preset main-job" >&2
  exit 1
fi
fw_plots=()
for session in "cpm-knee cpm-knee" "gait boards/sim/exercises/gait-70.yaml"; do
  read -r name exercise <<<"$session"
  [[ $exercise == */* ]] && exercise_arg="$repo/$exercise" || exercise_arg="$exercise"
  echo "== llrr-firmware --board boards/sim/board.yaml --exercise $exercise -> $out_dir/firmware-$name"
  "$llrr_firmware" --board "$repo/boards/sim/board.yaml" --exercise "$exercise_arg" --out "$out_dir/firmware-$name"
  for png in angles currents voltages; do fw_plots+=("$out_dir/firmware-$name/$png.png"); done
done
echo "== firmware plots:"
printf '   %s\n' "${fw_plots[@]}"
