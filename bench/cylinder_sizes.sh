#!/usr/bin/env bash
# ns per bond-step of the seed-002 hyperboloid in tension at three specimen sizes, the same
# particle radius (1.5 mm) and time step: 554 spheres (working set in the L2), 4848 (the default
# specimen, in the L3) and 49650 (in DRAM). Elastic steps only (strain below 3e-4), 1 thread,
# pinned to one core; ROUNDS rounds, the sizes interleaved. Prints one row a run.
#   bench/cylinder_sizes.sh [DRIVER] [ROUNDS] [CPU]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
driver="${1:-$here/../build/release/examples/icefrac-cylinder}"
rounds="${2:-3}"
cpu="${3:-1}"
out="$(mktemp -d /tmp/icefrac-sizes-XXXXXX)"
# length, diameter [m], steps (about 6e7 bond-steps each, strain at most 3e-4)
sizes=("0.0515 0.02575 4500" "0.1 0.05 2000" "0.21 0.105 200")
echo "| round | particles | bonds | steps | wall ns per bond-step | CPU ns per bond-step |"
echo "|---|---|---|---|---|---|"
for r in $(seq 1 "$rounds"); do
  for s in "${sizes[@]}"; do
    read -r len dia steps <<<"$s"
    dir="$out/$len"
    taskset -c "$cpu" "$driver" --mode hyperboloid-tension --length "$len" --diameter "$dia" --max-steps "$steps" \
      --max-strain 1 --stop-ratio 0 --threads 1 --snapshot-interval 0 --quiet --out "$dir" >/dev/null
    python3 -c "import json,sys; d=json.load(open('$dir/summary.json')); print(f\"| $r | {d['particles']} | {d['bonds']} | {d['steps']} | {d['ns_per_bond_step']:.1f} | {d['cpu_ns_per_bond_step']:.1f} |\")"
  done
done
rm -rf "$out"
