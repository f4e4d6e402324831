#!/usr/bin/env bash
# The README's engines command: installs the distributed engines that examples/lammps and
# examples/dealii run inside (only what is missing; deal.II alone is about 1.6 GiB, so this is
# opt-in and not part of scripts/test.sh), builds Release with both engines on, and runs the
# engine tests: ctest label `engines`, on 1 and 2 MPI ranks (np1 / np2 in their names).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash scripts/setup-debian.sh lammps liblammps-dev libfmt-dev openmpi-bin libdeal.ii-dev python3

# Open MPI refuses to run as root unless told; CI containers run as root.
if [ "$(id -u)" -eq 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi

# ON explicitly: a build directory configured before the packages were installed caches OFF.
cmake --preset release -DICEFRAC_BUILD_LAMMPS=ON -DICEFRAC_BUILD_DEALII=ON
cmake --build --preset release

found=$(ctest --test-dir build/release -N -L engines | sed -n 's/^Total Tests: *//p')
if [ "${found:-0}" -eq 0 ]; then
  # Until both engine examples exist, finding none is expected; once they do, CI must run them.
  if [ "${CI:-}" = "true" ] && [ -d examples/lammps ] && [ -d examples/dealii ]; then
    echo "engines: no test labelled 'engines' although examples/lammps and examples/dealii exist" >&2
    exit 1
  fi
  echo "engines: no engine tests found (examples/lammps: $([ -d examples/lammps ] && echo present || echo absent)," \
       "examples/dealii: $([ -d examples/dealii ] && echo present || echo absent))"
else
  # -j2: ctest gives an np2 test both cores (PROCESSORS 2) and runs np1 tests side by side
  ctest --test-dir build/release -L engines --output-on-failure -j2
fi
echo "engines: finished in $(( $(date +%s) - start )) s"
