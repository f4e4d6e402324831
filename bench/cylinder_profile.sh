#!/usr/bin/env bash
# Instructions per bond-step of the cylinder driver's step loop (callgrind): the difference of a
# LONG-step and a SHORT-step run of the default seed-002 hyperboloid in tension, 1 thread, so
# the setup cancels. Extra arguments go to the driver (e.g. --length 0.21 --diameter 0.105).
# Keeps the long run's profile in $OUT (callgrind_annotate --inclusive=yes $OUT/long.out).
#   bench/cylinder_profile.sh [DRIVER] [SHORT] [LONG] [driver options...]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
driver="${1:-$here/../build/release/examples/icefrac-cylinder}"
short="${2:-30}"
long="${3:-130}"
shift $(( $# < 3 ? $# : 3 ))
extra=("$@")
out="${OUT:-$(mktemp -d /tmp/icefrac-profile-XXXXXX)}"
mkdir -p "$out"
count() { # steps -> "instructions bond-steps"
  valgrind --tool=callgrind --callgrind-out-file="$out/$2.out" "$driver" --mode hyperboloid-tension --max-steps "$1" \
    --max-strain 1 --stop-ratio 0 --threads 1 --snapshot-interval 0 --quiet --out "$out/$2" ${extra[@]+"${extra[@]}"} >/dev/null 2>&1
  local ir; ir=$(callgrind_annotate "$out/$2.out" 2>/dev/null | awk '/PROGRAM TOTALS/ && !n++ {gsub(",", "", $1); print $1}')
  python3 -c "import json; d=json.load(open('$out/$2/summary.json')); print($ir, d['mean_interactions'] * d['steps'])"
}
read -r ir_s bs_s < <(count "$short" short)
read -r ir_l bs_l < <(count "$long" long)
python3 -c "print(f'instructions per bond-step: {($ir_l - $ir_s) / ($bs_l - $bs_s):.1f} ({int($bs_l - $bs_s)} bond-steps; profile in $out)')"
