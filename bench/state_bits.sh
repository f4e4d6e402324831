#!/usr/bin/env bash
# Do two commits give the same bits? Builds bench/state_bits.cpp against the headers of OLD and
# NEW (default: HEAD~1 and the work tree) and compares the hex dumps of their updates.
#   bash bench/state_bits.sh [OLD] [NEW]
set -euo pipefail
cd "$(dirname "$0")/.."
old=${1:-HEAD~1}
new=${2:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
headers() { # commit or "" (the work tree) -> an include directory
  if [ -z "$1" ]; then echo "$PWD/include"; return; fi
  mkdir -p "$work/$1" && git archive "$1" include | tar -x -C "$work/$1" && echo "$work/$1/include"
}
for side in old new; do
  ref=${!side}
  g++ -std=c++20 -O2 -I "$(headers "$ref")" -I /usr/include/eigen3 bench/state_bits.cpp -o "$work/$side"
  "$work/$side" > "$work/$side.txt"
done
if cmp -s "$work/old.txt" "$work/new.txt"; then
  echo "identical: $(wc -l < "$work/new.txt") lines ($old against ${new:-the work tree})"
else
  echo "DIFFERENT ($old against ${new:-the work tree}):"; diff "$work/old.txt" "$work/new.txt" | head -20; exit 1
fi
