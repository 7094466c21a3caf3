#!/bin/bash
# The escapes table of docs/simulate.md: both policies against the random (seeds
# 0..SEEDS-1), greedy and kernel adversaries on every problem file with a strategy, from the
# kernel's `start` and from the file's `[initial]`, DURATION simulated seconds each.
# Run by hand from the crate's root after `cargo build --release`:
#   SEEDS=20 DURATION=30 bash benches/escapes.sh
# V=path runs another build of vigil; FILES="a b" other problem files (names in problems/,
# or paths ending in .toml, e.g. benches/small-box.toml);
# POLICIES="kernel" only some of the policies (default "seed kernel"); each row's wall
# seconds go to stderr.
set -eu
SEEDS=${SEEDS:-100}
DURATION=${DURATION:-60}
V=${V:-./target/release/vigil}
DIR=$(mktemp -d)
outcome() { python3 -c "import sys,json; d=json.load(sys.stdin); print(d['outcome'])"; }
echo "| problem | start | policy | random escapes | greedy | kernel |"
echo "|---|---|---|---|---|---|"
for f in ${FILES:-convex-corner open-room pillar nonconvex-corner corridor}; do
  p=problems/$f.toml
  case $f in *.toml) p=$f; f=$(basename "$f" .toml) ;; esac
  k=$DIR/$f.kernel
  start=$($V synthesize "$p" --out "$k" --format json | python3 -c "
import sys,json; s=json.load(sys.stdin)['start']
print('' if s is None else f\"--start {s['x']},{s['y']} --rod-angle-deg {s['rod_angle_deg']}\")")
  for which in kernel-start initial; do
    if [ "$which" = kernel-start ]; then
      [ -z "$start" ] && { echo "| $f | kernel start | — | nothing kept | | |"; continue; }
      s=$start
    else
      s=""
    fi
    for pol in ${POLICIES:-seed kernel}; do
      t0=$(date +%s)
      esc=0
      for seed in $(seq 0 $((SEEDS - 1))); do
        o=$($V simulate "$p" $s --policy $pol --trigger free --kernel "$k" --adversary random --seed $seed --duration "$DURATION" --format json | outcome)
        [ "$o" = escaped ] && esc=$((esc + 1))
      done
      g=$($V simulate "$p" $s --policy $pol --trigger free --kernel "$k" --adversary greedy --duration "$DURATION" --format json | outcome)
      kk=$($V simulate "$p" $s --policy $pol --trigger free --kernel "$k" --adversary kernel --duration "$DURATION" --format json | outcome)
      kept=$($V simulate "$p" $s --policy $pol --trigger free --kernel "$k" --duration 0.001 --format json | python3 -c "import sys,json; print(json.load(sys.stdin)['start_kept'])")
      echo "| $f | $which (kept: $kept) | $pol | $esc / $SEEDS | $g | $kk |"
      echo "$f $which $pol: $(($(date +%s) - t0)) s wall" >&2
    done
  done
done
rm -rf "$DIR"
