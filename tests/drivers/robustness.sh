#!/usr/bin/env bash
# A driver as a hostile user meets it. Usage:
#   robustness.sh options   <driver> <work dir> <cmake> <json_field.cmake>
#   robustness.sh interrupt <driver> <work dir> <cmake> <json_field.cmake>
#   robustness.sh full-disk "<cylinder>;<rubble>;<floe>" <work dir> <cmake> <json_field.cmake>
#   robustness.sh wait-policy <driver> <work dir> <cmake> <json_field.cmake>
#   robustness.sh log <driver> <work dir> <cmake> <json_field.cmake>
# options: each bad option of the driver's table exits in [1, 127] with ONE line on stderr that
#   names the option; a renamed and a mistyped option, a negative seed, an empty run folder and
#   a snapshot interval too small exit 2 with the exact line (the new or closest name, the value
#   as typed). log: a run with stderr to a file writes plain lines (no carriage return) and ends
#   with a 100 % line that gives the totals. interrupt: SIGINT once the run steps -> 130, SIGTERM as soon as the run
#   folder exists (the cylinder is then generating its packing) -> 143; both leave a valid
#   summary.json with "interrupted": true and less reached than requested. full-disk: each
#   driver whose write fails (EFBIG under a file-size limit; ENOSPC on a 64 KiB tmpfs as root)
#   exits 1 naming the file and keeps what it wrote; 77 only if no limit can be set (1 if CI=true).
#   wait-policy: a run records OpenMP's wait policy, a short spin unless the caller set one.
set -u
kind=$1 driver=$2 work=$3 cmake=$4 json=$5
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
field() { "$cmake" -DFILE="$1" -DKEY="$2" -P "$json" 2>&1; }

# the smallest scenes that still step (setup well under a second), per driver
tiny() {
  case $(basename "$1") in
    icefrac-cylinder) echo "--particle-radius 5e-3 --cell-spheres 50 --quiet" ;;
    icefrac-rubble) echo "--width 10 --length 10 --fine-half-width 1 --fine-depth 1 --quiet" ;;
    icefrac-floe) echo "--floe-radius 2 --no-compare --quiet" ;;
  esac
}
# runs that last far longer than the test waits: the signal always lands mid-run
long_run() {
  case $(basename "$1") in
    icefrac-cylinder) echo "--strain-rate 0.01" ;;
    icefrac-rubble) echo "--duration 100" ;;
    icefrac-floe) echo "--duration 100" ;;
  esac
}

# short runs that write every kind of file (history, VTK, pictures, summary) within seconds
short_run() {
  case $(basename "$1") in
    icefrac-cylinder) echo "--max-steps 2000" ;;
    icefrac-rubble) echo "--duration 0.05" ;;
    icefrac-floe) echo "--duration 0.01" ;;
  esac
}

rm -rf "$work" && mkdir -p "$work" || exit 1
cd "$work" || exit 1

if [ "$kind" = options ]; then
  touch a_file
  # "name-expected-on-stderr option value ...": non-numeric, NaN, inf, negative, zero,
  # enormous, denormal, absurd thread counts and output rates, unknown flag, bad --out
  case $(basename "$driver") in
    icefrac-cylinder) table=(
      "--particle-radius --particle-radius abc" "--particle-radius --particle-radius nan" "--young --young inf" "--young --young -1"
      "--young --young 0" "--young --young 1e308" "--young --young 4e-320" "--density --density 1e-300"
      "--strain-rate --strain-rate 0" "--max-strain --max-strain 1e308" "--threads --threads 1000000"
      "--snapshot-interval --snapshot-interval -5" "--spread --spread nan" "--max-steps --max-steps 0"
      "--colour --colour red" "--out --out a_file" "--packing --packing no_such_file"
      "--particle-radius --particle-radius 1e-5") ;; # the last: more memory than the machine has
    icefrac-rubble) table=(
      "--duration --duration abc" "--duration --duration nan" "--duration --duration inf"
      "--duration --duration -1" "--duration --duration 0" "--duration --duration 1e308"
      "--block --block 1e-300" "--mass-scaling --mass-scaling 0" "--threads --threads 2000000"
      "--snapshot-interval --snapshot-interval 1e-6" "--snapshot-interval --snapshot-interval nan" "--event --event 3"
      "--sim --sim 9-9" "--bond-curve --bond-curve cubic" "--crush-cycle --crush-cycle -0.1" "--crush-residual --crush-residual 1.5" "--crush-residual --crush-residual 0.5" "--thickness-cov --thickness-cov 0.5" "--thickness-length --thickness-length 0" "--colour --colour red" "--out --out a_file"
      "--block --block 0.01 --width 1e4 --length 1e4 --fine-half-width 1e4 --fine-depth 1e4") ;;
    icefrac-floe) table=(
      "--young --young abc" "--young --young nan" "--young --young inf" "--young --young -1"
      "--young --young 0" "--young --young 1e308" "--young --young 4e-320" "--density --density 0"
      "--speed --speed 1e308" "--poisson --poisson nan" "--threads --threads 5000000"
      "--snapshot-interval --snapshot-interval 1e-7" "--duration --duration -1" "--colour --colour red"
      "--out --out a_file" "--floe-radius --element-size 0.01 --floe-radius 1000") ;;
    *) echo "no table for $driver"; exit 1 ;;
  esac
  for row in "${table[@]}"; do
    read -r name args <<< "$row"
    [[ "$args" == *--out* ]] || args="$args --out run"
    # shellcheck disable=SC2086 # the row's words are the arguments
    "$driver" $args > stdout.txt 2> stderr.txt < /dev/null
    rc=$?
    lines=$(wc -l < stderr.txt)
    if [ "$rc" -lt 1 ] || [ "$rc" -gt 127 ]; then fail "$args: exit $rc, expected 1..127"; continue; fi
    [ "$lines" -eq 1 ] || fail "$args: $lines lines on stderr, expected one: $(head -c 300 stderr.txt)"
    grep -q -e "$name" stderr.txt || fail "$args: stderr does not name $name: $(head -c 300 stderr.txt)"
  done
  # exact answers, exit 2: "expected line|argument|argument..." (the program's name is prepended)
  name=$(basename "$driver")
  case $name in
    icefrac-cylinder) exact=(
      "unknown option --sigma-t (renamed --cohesion)|--sigma-t|1e6"
      "unknown option --cundall-dampin: did you mean --cundall-damping?|--cundall-dampin|0.3"
      "--snapshot-interval 1e-300 would write more than 1000 VTK files over 0.02 s (--max-strain / --strain-rate): use 0 or at least 2e-05|--snapshot-interval|1e-300") ;;
    icefrac-rubble) exact=(
      "unknown option --vtk-interval (renamed --snapshot-interval)|--vtk-interval|0.1"
      "unknown option --dt-safty: did you mean --dt-safety?|--dt-safty|0.5"
      "--sim: must not be empty|--sim|"
      "--snapshot-interval 1e-300 would write more than 1000 VTK files over 4 s (--duration): use 0 or at least 0.004|--snapshot-interval|1e-300") ;;
    icefrac-floe) exact=(
      "unknown option --safety (renamed --dt-safety)|--safety|0.5"
      "unknown option --dt-safty: did you mean --dt-safety?|--dt-safty|0.5"
      "--snapshot-interval 1e-300 would write more than 1000 VTK files over 0.08 s (--duration): use 0 or at least 8.01e-05|--snapshot-interval|1e-300") ;;
  esac
  exact+=("--seed: must be a whole number >= 0, got '-1'|--seed|-1" "--out: must not be empty|--out|")
  rm -rf run
  for row in "${exact[@]}"; do
    IFS='|' read -r -a words <<< "$row|"
    expected="$name: ${words[0]}"
    args=("${words[@]:1}")
    [[ "${args[*]}" == *--out* ]] || args+=(--out run)
    "$driver" "${args[@]}" > stdout.txt 2> stderr.txt < /dev/null
    rc=$?
    [ "$rc" -eq 2 ] || fail "${args[*]}: exit $rc, expected 2"
    [ "$(cat stderr.txt)" = "$expected" ] || fail "${args[*]}: stderr '$(head -c 300 stderr.txt)', expected '$expected'"
  done
  [ ! -e run ] || fail "a refused option left a run folder"
  echo "${#table[@]} bad options and ${#exact[@]} exact answers of $name, $failures failures"
  exit $((failures > 0))
fi

if [ "$kind" = log ]; then
  # stderr is a file: no carriage-return updates, a plain last line at 100 % with the totals
  # shellcheck disable=SC2046
  "$driver" $(tiny "$driver" | sed 's/--quiet//') $(short_run "$driver") --out run > stdout.txt 2> stderr.txt < /dev/null
  rc=$?
  [ $rc -eq 0 ] || fail "exit $rc ($(head -c 300 stderr.txt))"
  if grep -q $'\r' stderr.txt; then fail "a carriage return on stderr"; fi
  last=$(tail -n 1 stderr.txt)
  [[ "$last" == *" 100% "* ]] || fail "the last line is not at 100 %: '$last'"
  steps=$(field run/summary.json steps)
  [[ "$last" == *"$steps steps"* ]] || fail "the last line does not give the $steps steps of summary.json: '$last'"
  [[ "$last" == *" s simulated"* && "$last" == *" s wall"* ]] || fail "the last line gives no simulated and wall time: '$last'"
  echo "$(wc -l < stderr.txt) lines on stderr, the last: $last"
  exit $((failures > 0))
fi

if [ "$kind" = interrupt ]; then
  # shellcheck disable=SC2046
  for signal in INT TERM; do
    out=run_$signal
    "$driver" $(tiny "$driver") $(long_run "$driver") --out $out > /dev/null 2> stderr_$signal.txt < /dev/null &
    pid=$!
    # the run folder exists once the handler is in place; SIGINT waits for the first history row
    for _ in $(seq 600); do
      if [ $signal = TERM ] && [ -d $out ]; then break; fi
      if [ $signal = INT ] && [ -f $out/history.csv ] && [ "$(wc -l < $out/history.csv)" -ge 2 ]; then break; fi
      sleep 0.05
    done
    kill -$signal $pid
    wait $pid
    rc=$?
    expected=$([ $signal = INT ] && echo 130 || echo 143)
    [ $rc -eq $expected ] || fail "SIG$signal: exit $rc, expected $expected ($(head -c 300 stderr_$signal.txt))"
    summary=$out/summary.json
    if [ ! -f $summary ]; then fail "SIG$signal: no $summary"; continue; fi
    [ "$(field $summary interrupted)" = ON ] || fail "SIG$signal: summary not marked interrupted: $(field $summary interrupted)"
    field $summary requested > /dev/null || fail "SIG$signal: summary has no 'requested'"
    field $summary reached > /dev/null || fail "SIG$signal: summary has no 'reached'"
    [ ! -e $summary.tmp ] || fail "SIG$signal: the temporary summary is left behind"
    echo "SIG$signal: exit $rc, reached $(field $summary reached | tr -d ' \n')"
  done
  exit $((failures > 0))
fi

if [ "$kind" = wait-policy ]; then
  # unless the user chose one, a driver re-runs itself with a short spin before OpenMP's threads
  # sleep (scene/parallel.hpp); a policy the user set is kept
  for policy in unset active; do
    out=run_$policy
    if [ $policy = unset ]; then
      # shellcheck disable=SC2046
      env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT "$driver" $(tiny "$driver") $(short_run "$driver") --out $out > /dev/null 2> stderr.txt < /dev/null
      expected="spin 1000"
    else
      # shellcheck disable=SC2046
      env OMP_WAIT_POLICY=$policy "$driver" $(tiny "$driver") $(short_run "$driver") --out $out > /dev/null 2> stderr.txt < /dev/null
      expected=$policy
    fi
    rc=$?
    [ $rc -eq 0 ] || { fail "$policy: exit $rc ($(head -c 300 stderr.txt))"; continue; }
    got=$(field $out/summary.json omp_wait_policy)
    [ "$got" = "$expected" ] || fail "OMP_WAIT_POLICY $policy: the run used '$got', expected $expected"
    echo "OMP_WAIT_POLICY $policy: the run used $got"
  done
  exit $((failures > 0))
fi

if [ "$kind" = full-disk ]; then
  # A write that fails must end the run like a full disk: exit 1, one line naming the file, and
  # what was written before kept (no half summary, no temporary left). Without privileges: the
  # driver runs under a file-size limit (RLIMIT_FSIZE, ulimit -f in KiB) with SIGXFSZ ignored
  # (an ignored disposition survives exec), so a write past the limit fails with EFBIG. As root
  # with a working mount, also on a 64 KiB tmpfs, where it fails with ENOSPC.
  ci_or_skip() { # a check that cannot run: a failure on CI (CI=true), else a skip
    if [ "${CI:-}" = true ]; then echo "FAIL (CI=true, so no skip): $*"; exit 1; fi
    echo "skipped: $*"; exit 77
  }
  limit_kib=4
  ( ulimit -f $limit_kib ) 2> ulimit.txt || ci_or_skip "cannot set a file-size limit: $(cat ulimit.txt)"
  IFS=';' read -r -a drivers <<< "$driver"
  # one failed run in folder $2 of driver $1: its exit, message, and what it left
  check_failed_run() {
    local d=$1 out=$2 how=$3 rc=$4 name file
    name=$(basename "$d")
    [ "$rc" -eq 1 ] || fail "$name ($how): exit $rc, expected 1 (a failed write)"
    [ "$(wc -l < stderr.txt)" -eq 1 ] || fail "$name ($how): expected one line on stderr: $(head -c 300 stderr.txt)"
    file=$(grep -o "$out/[^ ]*" stderr.txt | head -n 1)
    if [ -z "$file" ]; then fail "$name ($how): stderr names no file of $out: $(head -c 300 stderr.txt)"; return; fi
    # what was written before the failure is kept: the named file up to the failure (a summary
    # is written whole or not at all), the history's rows
    case $file in */summary.json) ;; *) [ -e "$file" ] || fail "$name ($how): $file, named, is gone" ;; esac
    [ -s "$out/history.csv" ] || fail "$name ($how): no history.csv kept"
    [ ! -s "$out/summary.json" ] || field "$out/summary.json" steps > /dev/null || fail "$name ($how): a half summary.json"
    [ -z "$(find "$out" -name '*.tmp')" ] || fail "$name ($how): a temporary file left: $(find "$out" -name '*.tmp')"
    echo "$name ($how): exit $rc: $(cat stderr.txt)"
  }
  for d in "${drivers[@]}"; do
    rm -rf limited
    # shellcheck disable=SC2046
    ( trap '' XFSZ; ulimit -f $limit_kib; exec "$d" $(tiny "$d") $(short_run "$d") --out limited/run ) > /dev/null 2> stderr.txt < /dev/null
    check_failed_run "$d" limited/run "EFBIG past a $limit_kib KiB file-size limit" $?
  done
  if [ "$(id -u)" != 0 ]; then
    echo "not root: the tmpfs (ENOSPC) run is left out; the file-size limit ran"
    exit $((failures > 0))
  fi
  mkdir -p full
  if ! mount -t tmpfs -o size=64k tmpfs full 2> mount.txt; then
    echo "the tmpfs (ENOSPC) run is left out, mount failed: $(cat mount.txt); the file-size limit ran"
    exit $((failures > 0))
  fi
  trap 'umount "$work/full"' EXIT
  for d in "${drivers[@]}"; do
    rm -rf full/*
    # shellcheck disable=SC2046
    "$d" $(tiny "$d") $(short_run "$d") --out full/run > /dev/null 2> stderr.txt < /dev/null
    check_failed_run "$d" full/run "ENOSPC on a 64 KiB tmpfs" $?
  done
  exit $((failures > 0))
fi
echo "unknown kind $kind"
exit 1
