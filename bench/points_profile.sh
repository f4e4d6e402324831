#!/bin/sh
# Instructions per material point of each variant of points_profile.cpp (callgrind, one loop of
# 1024 points each): bench/points_profile.sh <points_profile binary>
bin=${1:?usage: points_profile.sh <points_profile binary>}
for v in eigen sharp sharp_tangent rounded rounded_tangent; do
  out=$(mktemp)
  valgrind --tool=callgrind --callgrind-out-file="$out" --collect-atstart=no --toggle-collect='*run_*' "$bin" "$v" >/dev/null 2>&1
  ir=$(callgrind_annotate "$out" 2>/dev/null | awk '/PROGRAM TOTALS/ {gsub(",", "", $1); print $1; exit}')
  rm -f "$out"
  echo "$v $((ir / 1024)) instructions per point"
done
