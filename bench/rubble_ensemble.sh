#!/usr/bin/env bash
# The rubble driver's default scene as seed ensembles of the bond strength scatter, for both
# events: mean +- std over the seeds of P_t's peak / mean / std and of the panel line loads,
# against seed 001 Tables 2-3 (measured panels) and 10-11 (measured P_t and the paper's CEM).
#   bench/rubble_ensemble.sh [build-dir] [extra icefrac-rubble options...]
#   N=4 EVENTS="1 2" nice -n 10 bench/rubble_ensemble.sh build/release --threads 2
#   OUT=runs/no_pile_up EVENTS=2 bench/rubble_ensemble.sh build/release --threads 1 --no-pile-up
# Each event's folder $OUT/event<e>/ (OUT: runs/rubble_ensemble) holds summary.json, the plots
# ensemble_force.png and ensemble_panels.png, and one run folder per seed. Prints Markdown tables.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/release}"
shift || true
exe="$build/examples/icefrac-rubble"
[ -x "$exe" ] || { echo "no $exe: build the target icefrac-rubble first" >&2; exit 1; }
n="${N:-4}"
for e in ${EVENTS:-1 2}; do
  out="${OUT:-runs/rubble_ensemble}/event$e"
  "$exe" --event "$e" --ensemble "$n" --out "$out" --quiet "$@" > /dev/null
  python3 - "$out" <<'PY'
import json, sys
j = json.load(open(sys.argv[1] + "/summary.json"))
m, p = j["measured"], j["paper_simulation"]
print("event %d (%s), sim %s, %d seeds from %d, scatter %g, %.1f s simulated, wall %.0f s" % (
    j["event"], j["event_id"], j["sim"], j["members"], j["seed_base"], j["scatter"], j["simulated_time_s"], j["wall_time_s"]))
print("\n| P_t [MN] | measured | paper CEM | icefrac mean +- std | per seed |\n|---|---|---|---|---|")
for k in ("peak", "mean", "std"):
    key = k + "_force_mn"
    print("| %s | %.2f | %.2f | %.3f +- %.3f | %s |" % (k, m[key], p[key], j[key]["mean"], j[key]["std"],
          " ".join("%.3f" % r[key] for r in j["runs"])))
h = j["second_half"]
for k in ("peak", "mean", "std"):
    key = k + "_force_mn"
    print("| %s, t >= %.1f s | %.2f | %.2f | %.3f +- %.3f | %s |" % (k, h["from_s"], m[key], p[key], h[key]["mean"], h[key]["std"],
          " ".join("%.3f" % r["second_half"][key] for r in j["runs"])))
print("\neroded / piled blocks per seed: " + " ".join("%d/%d" % (r["eroded_blocks"], r["piled_blocks"]) for r in j["runs"]))
print("\n| panel | " + " | ".join(str(q["panel"]) for q in j["panels"]) + " |")
print("|---" * 10 + "|")
for what in ("mean", "max"):
    print("| %s icefrac / measured | " % what + " | ".join(
        "%.0f+-%.0f / %.0f" % (q[what + "_kn_per_m"]["mean"], q[what + "_kn_per_m"]["std"], q["measured_" + what + "_kn_per_m"])
        for q in j["panels"]) + " |")
print()
PY
done
