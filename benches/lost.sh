#!/bin/bash
# The lost-starts table of docs/simulate.md (issue 15, check 3), split by the plain kernel's
# verdict. Per problem file two kernels at the default grid: the plain one (`--hug 0`: the
# rod's freedom tested at each column only; its lost states are the ones the lattice game
# proves lost) and the default, robust one (`hug` = 1, which errs towards lost on purpose).
# * plain-lost starts: N lost states of the plain kernel (`synthesize --hug 0 --lost-starts
#   N`; lost in the robust kernel too, since it only removes kept states), split by their
#   plain V: V = 0 (to 3 decimals: the lattice target forces the rod blocked within the
#   horizon) and the threshold band 0 < V ≤ τ;
# * robust-only starts: N lost states of the robust kernel that the plain one keeps
#   (`synthesize --lost-starts N --kept-by PLAIN`): expected held.
# From each, the kernel adversary descending the plain kernel (`--adversary-kernel`; ADV=
# robust: the policies' kernel, as before) runs DURATION simulated seconds against both
# policies, which climb the robust kernel; "wins" = the target escaped. One line per start
# on stderr. Run by hand from the crate's root after `cargo build --release`:
#   N=20 DURATION=20 RAYON_NUM_THREADS=1 nice -n 10 bash benches/lost.sh
# V=path runs another build of vigil; FILES="a b" other problem files (names in problems/).
set -eu
N=${N:-20}
DURATION=${DURATION:-20}
V=${V:-./target/release/vigil}
ADV=${ADV:-plain}
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
list() {
  python3 -c "
import sys,json
for s in json.load(sys.stdin).get('lost_starts', []):
    print(f\"{s['x']},{s['y']},{s['rod_angle_deg']},{s['margin']},{s['time_to_loss']}\")"
}
# run FILE ROBUST ADVERSARY-KERNEL STARTS...: sets n, ws, wk (wins vs seed / kernel) and
# z, zs, zk (the same over the starts with V = 0).
run() {
  local f=$1 robust=$2 adv=$3; shift 3
  n=0; ws=0; wk=0; z=0; zs=0; zk=0
  for s in "$@"; do
    IFS=, read -r x y a m t <<< "$s"
    n=$((n + 1))
    zero=$(python3 -c "print(1 if round($m, 3) == 0 else 0)")
    z=$((z + zero))
    line="$f ($x, $y) $a° V=$m T=$t:"
    for pol in seed kernel; do
      o=$($V simulate "problems/$f.toml" --start "$x,$y" --rod-angle-deg "$a" --policy $pol --kernel "$robust" --adversary kernel --adversary-kernel "$adv" --duration "$DURATION" --format json | python3 -c "import sys,json; print(json.load(sys.stdin)['outcome'])")
      line="$line $pol $o"
      if [ "$o" = escaped ]; then
        if [ $pol = seed ]; then ws=$((ws + 1)); zs=$((zs + zero)); else wk=$((wk + 1)); zk=$((zk + zero)); fi
      fi
    done
    echo "$line" >&2
  done
}
echo "| problem | plain-lost starts | adversary wins vs seed / kernel | V = 0: n, wins vs seed / kernel | 0 < V ≤ τ: n, wins vs seed / kernel | robust-only lost starts | wins vs seed / kernel |"
echo "|---|---|---|---|---|---|---|"
for f in ${FILES:-convex-corner open-room pillar nonconvex-corner corridor}; do
  p=problems/$f.toml
  plain=$DIR/$f.plain.kernel
  robust=$DIR/$f.kernel
  lost=$($V synthesize "$p" --hug 0 --out "$plain" --lost-starts "$N" --format json | list)
  only=$($V synthesize "$p" --out "$robust" --lost-starts "$N" --kept-by "$plain" --format json | list)
  adv=$plain
  if [ "$ADV" = robust ]; then adv=$robust; fi
  echo "$f: plain-lost starts" >&2
  run "$f" "$robust" "$adv" $lost
  row="| $f | $n | $ws / $wk | $z: $zs / $zk | $((n - z)): $((ws - zs)) / $((wk - zk))"
  echo "$f: robust-only lost starts" >&2
  run "$f" "$robust" "$adv" $only
  echo "$row | $n | $ws / $wk |"
done
