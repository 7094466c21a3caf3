#!/bin/bash
# The lost-starts table of docs/simulate.md (issue 15, check 3): from N lost states of each
# problem file's kernel (`vigil synthesize --lost-starts N`: rod free, not kept, spread
# evenly over the lattice's lost nodes), the kernel adversary against both policies for
# DURATION simulated seconds; how many it wins (the target escapes).
# Run by hand from the crate's root after `cargo build --release`:
#   N=20 DURATION=20 bash benches/lost.sh
# V=path runs another build of vigil.
set -eu
N=${N:-20}
DURATION=${DURATION:-20}
V=${V:-./target/release/vigil}
DIR=$(mktemp -d)
echo "| problem | lost starts | kernel adversary wins vs seed | vs kernel |"
echo "|---|---|---|---|"
for f in convex-corner open-room pillar nonconvex-corner corridor; do
  p=problems/$f.toml
  k=$DIR/$f.kernel
  starts=$($V synthesize "$p" --out "$k" --lost-starts "$N" --format json | python3 -c "
import sys,json
for s in json.load(sys.stdin).get('lost_starts', []):
    print(f\"{s['x']},{s['y']},{s['rod_angle_deg']}\")")
  n=0; seed_wins=0; kernel_wins=0
  for s in $starts; do
    IFS=, read -r x y a <<< "$s"
    n=$((n + 1))
    for pol in seed kernel; do
      o=$($V simulate "$p" --start "$x,$y" --rod-angle-deg "$a" --policy $pol --kernel "$k" --adversary kernel --duration "$DURATION" --format json | python3 -c "import sys,json; print(json.load(sys.stdin)['outcome'])")
      if [ "$o" = escaped ]; then
        [ $pol = seed ] && seed_wins=$((seed_wins + 1)) || kernel_wins=$((kernel_wins + 1))
      fi
    done
  done
  echo "| $f | $n | $seed_wins / $n | $kernel_wins / $n |"
done
rm -rf "$DIR"
