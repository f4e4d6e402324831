#!/usr/bin/env bash
# 1 against 2 MPI ranks of icefrac-lammps (bond style icefrac/cpm) on a seed-002-like hyperboloid
# (100 mm long, 50 mm ends, 40 mm neck), its packing exported by icefrac-cylinder at a finer
# element radius, atoms numbered along a Z-order curve. bench.in for STEPS steps with the peak
# sampled every PEAK_EVERY steps; the 1-rank run pinned to core 1. Prints each run's loop time,
# the speed-up, LAMMPS' memory per rank, and checks that the thermo lines of the two runs are
# identical. examples/lammps/README.md, "Scaling", has the figures of this machine.
#   bench/lammps_scaling.sh [BUILD_DIR] [RADIUS] [STEPS] [ROUNDS]   (default build/release 4e-4 200 2)
#   OUT=dir (default out/lammps-scaling), PEAK_EVERY=N (default 10)
# RADIUS 4e-4 gives 293384 spheres and 1942351 bonds (about 1 GB on 1 rank); the time per step
# grows with the bonds, about as RADIUS^-3.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
radius=${2:-4e-4}
steps=${3:-200}
rounds=${4:-2}
out=${OUT:-out/lammps-scaling}
peak_every=${PEAK_EVERY:-10}
bin=$build/examples
decks=examples/lammps
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
for b in icefrac-cylinder icefrac-lammps icefrac-lammps-specimen; do
  [ -x "$bin/$b" ] || { echo "lammps_scaling.sh: no $bin/$b (build it with ICEFRAC_BUILD_LAMMPS=ON)" >&2; exit 2; }
done
mkdir -p "$out"
spec=$out/hyperboloid-$radius
if [ ! -f "$spec.data" ]; then
  "$bin/icefrac-cylinder" --mode hyperboloid-tension --particle-radius "$radius" --strain-rate 0.5 --max-steps 1 \
    --export-packing "$out/packing-$radius.txt" --out "$out/export" --quiet > /dev/null
  "$bin/icefrac-lammps-specimen" packing "$out/packing-$radius.txt" "$radius" 0.5 "$spec" zorder
fi
thermo() { grep -E '^ +[0-9]+ -?[0-9]' "$1"; }
loop() { sed -n 's/^Loop time of \([0-9.e+-]*\) on.*/\1/p' "$1"; }
echo "$(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg); $(grep -h 'atoms$' "$spec.data" | head -1), $(grep -h 'bonds$' "$spec.data" | head -1), $steps steps"
run=(-in "$decks/bench.in" -var spec "$spec" -var decks "$decks" -var steps "$steps" -var peak_every "$peak_every" -screen none)
for r in $(seq "$rounds"); do
  taskset -c 1 "$bin/icefrac-lammps" "${run[@]}" -var np 1 -log "$out/np1-$r.log"
  mpirun -np 2 --bind-to core "$bin/icefrac-lammps" "${run[@]}" -var np 2 -log "$out/np2-$r.log"
  t1=$(loop "$out/np1-$r.log") t2=$(loop "$out/np2-$r.log")
  if ! diff <(thermo "$out/np1-$r.log") <(thermo "$out/np2-$r.log") > /dev/null; then
    echo "round $r: thermo lines of 1 and 2 ranks differ" >&2
    exit 1
  fi
  echo "round $r: loop time 1 rank $t1 s, 2 ranks $t2 s, speed-up $(echo "scale=3; $t1 / $t2" | bc); thermo lines identical"
done
for n in 1 2; do
  echo "np$n: $(grep -h 'Per MPI rank memory' "$out/np$n-1.log")"
  grep -hE '^(Bond|Comm|Modify|Other) ' "$out/np$n-1.log" | sed "s/^/np$n: /"
done
