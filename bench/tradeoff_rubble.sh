#!/usr/bin/env bash
# The rubble driver's resolution trade, measured: fine-block size (with the layers that keep
# them cubes) and simulated time against wall time and the three statistics of P_t (peak, mean,
# std), event 1 sim 1-1 unless told otherwise.
#   bench/tradeoff_rubble.sh [build-dir] [extra icefrac-rubble options...]
#   CASES="0.76:1 0.38:2 0.25:3 0.19:4" DURATIONS="3 6" bench/tradeoff_rubble.sh build/release --threads 1
# CASES lists block:layers pairs. Prints a Markdown table; each run's folder is kept under
# runs/tradeoff_rubble/.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/release}"
shift || true
exe="$build/examples/icefrac-rubble"
[ -x "$exe" ] || { echo "no $exe: build the target icefrac-rubble first" >&2; exit 1; }
cases="${CASES:-0.76:1 0.38:2 0.25:3}"
durations="${DURATIONS:-3 6}"
echo "| block [m] | layers | blocks (fine) | simulated [s] | dt [s] | wall [s] | wall / simulated s | peak [MN] | mean [MN] | std [MN] |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for c in $cases; do
  b="${c%%:*}"
  layers="${c##*:}"
  for d in $durations; do
    out="runs/tradeoff_rubble/b${b}_l${layers}_t${d}"
    "$exe" --block "$b" --layers "$layers" --duration "$d" --out "$out" --quiet --vtk-interval 0 "$@" > /dev/null
    python3 - "$out/summary.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
print("| %.2f | %d | %d (%d) | %.0f | %.2e | %.0f | %.0f | %.3f | %.3f | %.3f |" % (
    j["block_size_m"], j["layers"], j["blocks"], j["fine_blocks"], j["simulated_time_s"], j["dt_s"], j["wall_time_s"],
    j["wall_time_s"] / j["simulated_time_s"], j["peak_force_mn"], j["mean_force_mn"], j["std_force_mn"]))
PY
  done
done
