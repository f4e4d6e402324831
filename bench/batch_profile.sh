#!/bin/sh
# Instructions per material point of update_batch and of the scalar loop over the same points
# (callgrind, one loop of 1024 points each): bench/batch_profile.sh <batch_profile binary>
bin=${1:?usage: batch_profile.sh <batch_profile binary>}
for v in scalar_float batch_float scalar_double batch_double scalar_tangent_float batch_tangent_float scalar_tangent_double batch_tangent_double; do
  out=$(mktemp)
  valgrind --tool=callgrind --callgrind-out-file="$out" --collect-atstart=no --toggle-collect='*run_*' "$bin" "$v" >/dev/null 2>&1
  ir=$(callgrind_annotate "$out" 2>/dev/null | awk '/PROGRAM TOTALS/ {gsub(",", "", $1); print $1; exit}')
  rm -f "$out"
  echo "$v $((ir / 1024)) instructions per point"
done
