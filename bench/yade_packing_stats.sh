#!/usr/bin/env bash
# Yade's randomDensePack statistics (bench/yade_packing_stats.py) on seed 002's hyperboloid and
# the 50 x 50 mm cylinder over several seeds, one run at a time at low priority (about a
# minute each), gathered with their mean and spread into one JSON.
#   bench/yade_packing_stats.sh [OUT_JSON] [SEEDS...]
# Defaults: tests/data/yade/packing_stats.json, seeds 1 2 3 4 5. Per-run files (statistics,
# specimen and compacted cell as 'x y z r') stay in $OUT (default /tmp/icefrac-yade-stats); an
# existing per-run file is reused.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
dest="${1:-$here/../tests/data/yade/packing_stats.json}"
shift || true
seeds=("${@:-1 2 3 4 5}")
read -r -a seeds <<< "${seeds[*]}"
command -v yade >/dev/null || { echo "yade is not installed (apt-get install yade)"; exit 1; }
out="${OUT:-/tmp/icefrac-yade-stats}"
mkdir -p "$out"
for shape in hyperboloid cylinder; do
  for s in "${seeds[@]}"; do
    f="$out/${shape}_$s.json"
    [ -s "$f" ] && continue
    echo "== Yade randomDensePack $shape seed $s"
    OMP_NUM_THREADS=1 nice -n 10 yade -j1 -n -x "$here/yade_packing_stats.py" "$f" "$shape" "$s" "$out/${shape}_$s.txt" \
      "$out/${shape}_${s}_cell.txt" > "$out/${shape}_$s.log" 2>&1 \
      || { echo "yade failed, see $out/${shape}_$s.log"; exit 1; }
  done
done
version=$(yade --version 2>/dev/null | sed -n 's/^Yade version: *//p' | head -1)
python3 - "$out" "$dest" "$version" "${seeds[@]}" <<'PY'
import json, statistics, sys
out, dest, version, seeds = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
keys = ["particles", "solid_fraction", "porosity", "particles_per_m3", "bonds_per_particle", "radius_mean_m", "radius_std_m",
        "radius_min_m", "radius_max_m", "cell_solid_fraction", "cell_bonds_per_particle", "cell_dispersion_2d",
        "cell_dispersion_3d"]
doc = {"origin": f"Yade {version} (Debian 12 package yade), pack.randomDensePack(predicate, radius=1.5e-3, "
                  "spheresInCell=2000, rRelFuzz=0, seed=SEED), measured by bench/yade_packing_stats.py",
       "command": "bench/yade_packing_stats.sh tests/data/yade/packing_stats.json " + " ".join(seeds),
       "yade_version": version, "bonds": "pairs with |xi - xj| < 1.5 (ri + rj), per particle (coordination is twice this)",
       "cell_dispersion": "variance / mean of the number of centres in the boxes of a partition of the compacted periodic "
                          "cell, round(side / window) boxes a side, mean over the 8 partitions shifted by 0 or half a box; "
                          "window 2 (_2d) or 3 (_3d) diameters",
       "shapes": {}}
for shape in ("hyperboloid", "cylinder"):
    runs = [json.load(open(f"{out}/{shape}_{s}.json")) for s in seeds]
    d = {k: runs[0][k] for k in ("length_m", "end_radius_m", "neck_ratio", "radius_m", "spheres_in_cell", "interaction_factor",
                                 "specimen_volume_m3")}
    d["seeds"] = [int(s) for s in seeds]
    d["runs"] = [{k: r[k] for k in keys + ["bonds", "seed"]} for r in runs]
    d["mean"] = {k: statistics.fmean(r[k] for r in runs) for k in keys}
    d["std"] = {k: statistics.stdev(r[k] for r in runs) if len(runs) > 1 else 0.0 for k in keys}
    doc["shapes"][shape] = d
    m, s = d["mean"], d["std"]
    print(f"{shape}: {m['particles']:.0f} +- {s['particles']:.0f} particles, solid fraction {m['solid_fraction']:.4f} +- "
          f"{s['solid_fraction']:.4f} (cell {m['cell_solid_fraction']:.4f}), bonds/particle {m['bonds_per_particle']:.4f} +- "
          f"{s['bonds_per_particle']:.4f} (cell {m['cell_bonds_per_particle']:.4f}), cell dispersion 2d / 3d "
          f"{m['cell_dispersion_2d']:.4f} +- {s['cell_dispersion_2d']:.4f} / {m['cell_dispersion_3d']:.4f} +- {s['cell_dispersion_3d']:.4f}")
json.dump(doc, open(dest, "w"), indent=1)
print("->", dest)
PY
