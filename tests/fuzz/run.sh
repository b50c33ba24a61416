#!/bin/sh
# tests/fuzz/run.sh BUILD_DIR MODE N [TARGET...] — runs the libFuzzer targets one after another (never two at
# once: the machine's cores are shared), each from its committed seeds (tests/fuzz/corpus/<target>) plus
# the corpus it grew before (BUILD_DIR/corpus/<target>, outside the repository).
#   MODE seconds: N seconds per target (make fuzz: FUZZ_SECONDS; make test: 20)
#   MODE runs:    N executions per target (the 10-million-execution runs of tests/fuzz/README.md)
#   MODE ci:      N executions per target from the committed seeds only, with a fixed random seed, into a
#                 throw-away corpus: the same inputs on every machine and every run (make test), so a red
#                 test means a change broke something, never that the dice found an old bug today
# A crash, leak, timeout or out-of-memory input is saved as BUILD_DIR/artifacts/<target>-crash-... and makes
# the script exit 1 after the remaining targets have run.
# FUZZ_JOBS=N runs N targets at a time (make test passes the core count: its other stages are done by then, and
# each target is one process on one core); the default, 1, keeps the cores free for other work during long runs.
set -u
build=$1; mode=$2; n=$3; shift 3
targets=${*:-scene obj ply stl render texture}
here=$(cd "$(dirname "$0")" && pwd)
status=0
mkdir -p "$build/artifacts"
# One target; its summary line is printed when it ends. Returns 1 if it failed.
fuzz_one() {
  t=$1
  mkdir -p "$build/corpus/$t"
  corpus="$build/corpus/$t"
  case "$mode" in
    runs) limit="-runs=$n" ;;
    ci) limit="-runs=$n -seed=1"; corpus=$(mktemp -d) ;;
    *) limit="-max_total_time=$n" ;;
  esac
  # -timeout: a single input that takes 10 s is a hang (FUZZ_TIMEOUT: more, for a long run on a machine busy
  # with other work, where a starved process is not a hang). -rss_limit_mb: a run that needs 2 GB is
  # unbounded memory. -max_len: the seeds are small; 4 KB inputs reach every branch of these formats.
  failed=0
  if ! "$build/tests/fuzz/fuzz_$t" "$corpus" "$here/corpus/$t" $limit -timeout="${FUZZ_TIMEOUT:-10}" -rss_limit_mb=2048 \
       -max_len=4096 -print_final_stats=1 -artifact_prefix="$build/artifacts/$t-" > "$build/fuzz_$t.log" 2>&1; then
    failed=1
  fi
  [ "$mode" = ci ] && rm -rf "$corpus"
  echo "== fuzz_$t ($mode $n): $(grep -E "stat::number_of_executed_units|stat::average_exec_per_sec" "$build/fuzz_$t.log" | tr '\n' ' ')"
  if [ $failed = 1 ]; then echo "fuzz_$t FAILED: see $build/fuzz_$t.log and $build/artifacts/"; return 1; fi
  return 0
}

# FUZZ_JOBS lanes, each running its targets one after another; the targets dealt out in turn, the slowest
# (texture) first, so that with two lanes the others run beside it.
jobs=${FUZZ_JOBS:-1}
case "$jobs" in
  ''|*[!0-9]*|0) echo "run.sh: FUZZ_JOBS must be a whole number from 1, not '$jobs'" >&2; exit 2 ;;
esac
ordered=$(for t in $targets; do [ "$t" = texture ] && echo "$t"; done; for t in $targets; do [ "$t" != texture ] && echo "$t"; done)
lane=0
pids=""
while [ "$lane" -lt "$jobs" ]; do
  mine=$(echo "$ordered" | awk -v j="$jobs" -v l="$lane" 'NF && (NR - 1) % j == l')
  ( lane_status=0; for t in $mine; do fuzz_one "$t" || lane_status=1; done; exit $lane_status ) &
  pids="$pids $!"
  lane=$((lane + 1))
done
for p in $pids; do wait "$p" || status=1; done
exit $status
