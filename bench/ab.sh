#!/bin/bash
# bench/ab.sh OLD NEW SCENE [ROUNDS] [phong render options...]
#
# Two builds of `phong` side by side on one scene: ROUNDS (default 8) rounds, each running OLD then NEW
# (`phong render SCENE --benchmark 15 --threads 1`, pinned to processor 0 with taskset: this machine's two
# processors are not equally fast and the VM drifts, so only alternating pairs on one processor compare).
# Prints both medians and the median of the pairs' ratios NEW/OLD with its range. For the before/after of a
# change: copy build/phong aside, rebuild, run this on the scenes the change could move, and on others.
set -euo pipefail
old=$1 new=$2 scene=$3 rounds=${4:-8}
shift $(( $# < 4 ? $# : 4 ))
median() { python3 -c "import json,sys;print(json.load(sys.stdin)['median_ms'])"; }
for _ in $(seq "$rounds"); do
  a=$(taskset -c 0 "$old" render "$scene" --benchmark 15 --threads 1 "$@" 2>/dev/null | median)
  b=$(taskset -c 0 "$new" render "$scene" --benchmark 15 --threads 1 "$@" 2>/dev/null | median)
  echo "$a $b"
done | python3 -c "
import statistics as st, sys
rows = [tuple(map(float, line.split())) for line in sys.stdin]
r = [b / a for a, b in rows]
print('old %.2f ms  new %.2f ms  new/old median of pairs %.3f (%.3f-%.3f), %d pairs' % (
    st.median(a for a, _ in rows), st.median(b for _, b in rows), st.median(r), min(r), max(r), len(r)))"
