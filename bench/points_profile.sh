#!/bin/sh
# Instructions per material point of each variant of a profile binary (callgrind, one loop of
# 1024 points each): bench/points_profile.sh <points_profile binary> [variant ...]
# (default: every variant of points_profile.cpp; bench/batch_profile.sh passes batch_profile's)
bin=${1:?usage: points_profile.sh <profile binary> [variant ...]}
shift
[ $# -gt 0 ] || set -- eigen eigen_floor sharp sharp_tangent rounded rounded_tangent
for v in "$@"; do
  out=$(mktemp)
  valgrind --tool=callgrind --callgrind-out-file="$out" --collect-atstart=no --toggle-collect='*run_*' "$bin" "$v" >/dev/null 2>&1
  ir=$(callgrind_annotate "$out" 2>/dev/null | awk '/PROGRAM TOTALS/ {gsub(",", "", $1); print $1; exit}')
  rm -f "$out"
  echo "$v $((ir / 1024)) instructions per point"
done
