#!/usr/bin/env bash
# Builds the libFuzzer harnesses of tests/fuzz with clang++ (ASan + UBSan) and runs each (one per core at once) from its
# seed corpus with a fixed libFuzzer seed (FUZZ_SEED, default 1) for at most FUZZ_RUNS (200000)
# executions or FUZZ_SECONDS (30), whichever ends first. With a fixed seed and corpus, and
# -use_cmp=0 (comparison tracing makes the mutations depend on addresses), the inputs are one
# deterministic sequence (checked: two runs reach the same coverage and corpus), so a run explores a prefix of the FUZZ_RUNS inputs that a clean
# local run has checked: a faster CI machine stops at the count, a slower one earlier, and neither
# meets an input nobody ran. Raise both to search further (FUZZ_RUNS=-1: no cap). Fails on any finding: the input
# that broke the contract is left in build/fuzz/findings/<harness>/ and printed; copy it into
# tests/fuzz/corpus/<harness>/ once fixed, so the normal suite replays it from then on.
#   bash scripts/fuzz.sh [harness ...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-30}
max_runs=${FUZZ_RUNS:-200000}
# clang++ and its libFuzzer runtime, from Debian's packages, only what is missing
bash scripts/setup-debian.sh clang libclang-rt-14-dev
cmake -S . -B build/fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DICEFRAC_BUILD_TESTS=OFF -DICEFRAC_BUILD_BENCH=OFF -DICEFRAC_BUILD_EXAMPLES=OFF -DICEFRAC_BUILD_FUZZ=ON >/dev/null
harnesses=("$@")
if [ ${#harnesses[@]} -eq 0 ]; then
  for f in tests/fuzz/*.cpp; do
    h=$(basename "$f" .cpp)
    [ "$h" = replay_main ] || harnesses+=("$h")
  done
fi
cmake --build build/fuzz -j2 --target "${harnesses[@]/#/icefrac-fuzz-}"
# one harness's run; its report goes to build/fuzz/<harness>.report, its result to .status
fuzz_one() {
  local h=$1 work=build/fuzz/corpus/$1 findings=build/fuzz/findings/$1 log=build/fuzz/$1.log t0 result elapsed runs found slow
  rm -rf "$work" "$findings"
  mkdir -p "$work" "$findings"
  cp tests/fuzz/corpus/"$h"/* "$work"/ 2>/dev/null || true
  t0=$(date +%s)
  if UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 build/fuzz/tests/fuzz/icefrac-fuzz-"$h" "$work" \
      -seed="${FUZZ_SEED:-1}" -use_cmp=0 -max_total_time="$seconds" -runs="$max_runs" -print_final_stats=1 -artifact_prefix="$findings/" -max_len=512 >"$log" 2>&1; then
    result=clean
  else
    result=FINDING
  fi
  elapsed=$(( $(date +%s) - t0 ))
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
  # libFuzzer stops at its first finding, so this is 0 or 1 per run; slow-unit-* files are inputs
  # that took over 10 s (kept to look at, not contract breaks)
  found=$(find "$findings" -type f ! -name "slow-unit-*" | wc -l)
  slow=$(find "$findings" -type f -name "slow-unit-*" | wc -l)
  {
    echo "fuzz: $h: $runs executions, $elapsed s, $found findings ($result), $slow slow inputs kept"
    if [ "$result" != clean ]; then
      grep -m3 -E 'contract broken|ERROR: |runtime error' "$log" || tail -5 "$log"
      ls "$findings"
    fi
  } > build/fuzz/"$h".report
  echo "$result" > build/fuzz/"$h".status
}
# the harnesses are single-threaded: as many at once as there are cores (each keeps its fixed
# seed, so its inputs do not depend on what runs beside it)
jobs_max=$(nproc)
for h in "${harnesses[@]}"; do rm -f build/fuzz/"$h".report build/fuzz/"$h".status; done # no stale "clean"
for h in "${harnesses[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs_max" ]; do wait -n || true; done
  fuzz_one "$h" &
done
wait
status=0
for h in "${harnesses[@]}"; do
  cat build/fuzz/"$h".report 2>/dev/null || echo "fuzz: $h: no report (its run died)"
  [ "$(cat build/fuzz/"$h".status 2>/dev/null)" = clean ] || status=1
done
exit $status
