#!/usr/bin/env bash
# Yade and icefrac-cylinder side by side on the SAME hyperboloid packing, seed 002's ice CPM
# parameters, Yade's uniaxial test (UniaxialStrainer on the end particles, damping 0.4,
# dt = 0.8 P-wave, bonds within 1.5 (r1 + r2) on the first step, tension 0.05/s,
# compression 0.5/s, stop at half the peak). Prints one table.
#   bench/yade_side_by_side.sh [BUILD_DIR] [LENGTH_m] [NECK_RATIO] [RADIUS_m]
# Defaults: build/release, 0.05 m, 0.68 (Yade's uniax.py specimen, ~400 particles). Seed 002's
# own specimen is 0.1 m with neck ratio 0.8 (~5000 particles, minutes per Yade test).
# Needs Debian's `yade` package (apt-get install yade); both codes run on 1 thread.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="${1:-$here/../build/release}"
length="${2:-0.05}"
neck="${3:-0.68}"
radius="${4:-1.5e-3}"
driver="$build/examples/icefrac-cylinder"
command -v yade >/dev/null || { echo "yade is not installed (apt-get install yade)"; exit 1; }
[ -x "$driver" ] || { echo "build icefrac-cylinder first: $driver"; exit 1; }
out="${OUT:-$(mktemp -d /tmp/icefrac-yade-XXXXXX)}"
mkdir -p "$out"
echo "== Yade (packing, tension, compression) in $out"
if [ -z "${SKIP_YADE:-}" ]; then # SKIP_YADE=1 OUT=dir reuses a finished Yade run
  OMP_NUM_THREADS=1 yade -j1 -n -x "$here/yade_uniax.py" "$out" "$length" "$neck" "$radius" > "$out/yade.log" 2>&1
fi
area=$(python3 -c "import json;print(json.load(open('$out/yade_tension.json'))['area_m2'])")
diameter=$(python3 -c "print($length/2)")
for mode in tension compression; do
  echo "== icefrac-cylinder hyperboloid-$mode on the same packing"
  OMP_NUM_THREADS=1 "$driver" --mode "hyperboloid-$mode" --loading ends --packing "$out/packing.txt" --packing-axis 2 \
    --area "$area" --length "$length" --diameter "$diameter" --neck-ratio "$neck" --particle-radius "$radius" \
    --stress-every 10 --threads 1 --snapshot-interval 0 --quiet --out "$out/icefrac_$mode"
done
python3 - "$out" <<'PY'
import json, sys
d = sys.argv[1]
y = {m: json.load(open(f"{d}/yade_{m}.json")) for m in ("tension", "compression")}
i = {m: json.load(open(f"{d}/icefrac_{m}/summary.json")) for m in ("tension", "compression")}
print(f"\nsame packing: {y['tension']['particles']} particles, {y['tension']['bonds']} bonds (Yade), "
      f"{i['tension']['bonds']} bonds (icefrac); stress area {y['tension']['area_m2']:.6g} m^2")
print("| quantity | Yade 2023.02a | icefrac | icefrac / Yade |")
print("|---|---|---|---|")
def row(name, a, b, fmt):
    print(f"| {name} | {fmt.format(a)} | {fmt.format(b)} | {b / a:.3f} |")
for m in ("tension", "compression"):
    row(f"peak {m} stress [MPa]", y[m]['peak_stress_pa'] * 1e-6, i[m]['peak_stress_pa'] * 1e-6, "{:.4f}")
    row(f"strain at {m} peak", y[m]['strain_at_peak'], i[m]['strain_at_peak'], "{:.4e}")
    row(f"steps to half the {m} peak", y[m]['steps'], i[m]['steps'], "{:d}")
    row(f"ns per bond-step ({m}, 1 thread)", y[m]['ns_per_bond_step'], i[m]['ns_per_bond_step'], "{:.1f}")
    if 'cpu_ns_per_bond_step' in y[m]:
        row(f"CPU ns per bond-step ({m}, 1 thread)", y[m]['cpu_ns_per_bond_step'], i[m]['cpu_ns_per_bond_step'], "{:.1f}")
ry = abs(y['compression']['peak_stress_pa'] / y['tension']['peak_stress_pa'])
ri = abs(i['compression']['peak_stress_pa'] / i['tension']['peak_stress_pa'])
row("compressive / tensile strength", ry, ri, "{:.3f}")
PY
