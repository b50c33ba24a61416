#!/bin/sh
# run_shards.sh N COMMAND...: runs a GoogleTest binary as N shards at once (GTEST_TOTAL_SHARDS), one per
# core, and fails if any shard fails; each shard's output is printed after it ends, whole.
set -u
n=$1; shift
dir=$(mktemp -d)
pids=""
i=0
while [ $i -lt "$n" ]; do
  GTEST_TOTAL_SHARDS=$n GTEST_SHARD_INDEX=$i "$@" >"$dir/$i.log" 2>&1 &
  pids="$pids $!"
  i=$((i + 1))
done
status=0
i=0
for p in $pids; do
  wait "$p" || status=1
  echo "---- shard $i of $n"; cat "$dir/$i.log"
  i=$((i + 1))
done
rm -rf "$dir"
exit $status
