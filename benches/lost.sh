#!/bin/bash
# The lost-starts table of docs/simulate.md (issue 15, check 3): from N lost states of each
# problem file's kernel (`vigil synthesize --lost-starts N`: rod free, not kept, spread
# evenly over the lattice's lost nodes), the kernel adversary against both policies for
# DURATION simulated seconds; how many it wins (the target escapes), split into the starts
# with V = 0 (to 3 decimals: the lattice game's target forces the rod blocked within the
# horizon) and those in the threshold band 0 < V ≤ τ. One line per start on stderr.
# Run by hand from the crate's root after `cargo build --release`:
#   N=20 DURATION=20 bash benches/lost.sh
# V=path runs another build of vigil; FILES="a b" other problem files (names in problems/).
set -eu
N=${N:-20}
DURATION=${DURATION:-20}
V=${V:-./target/release/vigil}
DIR=$(mktemp -d)
echo "| problem | lost starts | kernel adversary wins vs seed | vs kernel | V = 0: n, wins vs seed / kernel | 0 < V ≤ τ: n, wins vs seed / kernel |"
echo "|---|---|---|---|---|---|"
for f in ${FILES:-convex-corner open-room pillar nonconvex-corner corridor}; do
  p=problems/$f.toml
  k=$DIR/$f.kernel
  starts=$($V synthesize "$p" --out "$k" --lost-starts "$N" --format json | python3 -c "
import sys,json
for s in json.load(sys.stdin).get('lost_starts', []):
    print(f\"{s['x']},{s['y']},{s['rod_angle_deg']},{s['margin']},{s['time_to_loss']}\")")
  n=0; seed_wins=0; kernel_wins=0; z=0; zs=0; zk=0
  for s in $starts; do
    IFS=, read -r x y a m t <<< "$s"
    n=$((n + 1))
    zero=$(python3 -c "print(1 if round($m, 3) == 0 else 0)")
    z=$((z + zero))
    line="$f ($x, $y) $a° V=$m T=$t:"
    for pol in seed kernel; do
      o=$($V simulate "$p" --start "$x,$y" --rod-angle-deg "$a" --policy $pol --kernel "$k" --adversary kernel --duration "$DURATION" --format json | python3 -c "import sys,json; print(json.load(sys.stdin)['outcome'])")
      line="$line $pol $o"
      if [ "$o" = escaped ]; then
        if [ $pol = seed ]; then seed_wins=$((seed_wins + 1)); zs=$((zs + zero)); else kernel_wins=$((kernel_wins + 1)); zk=$((zk + zero)); fi
      fi
    done
    echo "$line" >&2
  done
  echo "| $f | $n | $seed_wins / $n | $kernel_wins / $n | $z: $zs / $zk | $((n - z)): $((seed_wins - zs)) / $((kernel_wins - zk)) |"
done
rm -rf "$DIR"
