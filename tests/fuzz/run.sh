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
set -u
build=$1; mode=$2; n=$3; shift 3
targets=${*:-scene obj ply stl render texture}
here=$(cd "$(dirname "$0")" && pwd)
status=0
mkdir -p "$build/artifacts"
for t in $targets; do
  mkdir -p "$build/corpus/$t"
  corpus="$build/corpus/$t"
  case "$mode" in
    runs) limit="-runs=$n" ;;
    ci) limit="-runs=$n -seed=1"; corpus=$(mktemp -d) ;;
    *) limit="-max_total_time=$n" ;;
  esac
  echo "== fuzz_$t ($mode $n)"
  # -timeout: a single input that takes 10 s is a hang (FUZZ_TIMEOUT: more, for a long run on a machine busy
  # with other work, where a starved process is not a hang). -rss_limit_mb: a run that needs 2 GB is
  # unbounded memory. -max_len: the seeds are small; 4 KB inputs reach every branch of these formats.
  if ! "$build/tests/fuzz/fuzz_$t" "$corpus" "$here/corpus/$t" $limit -timeout="${FUZZ_TIMEOUT:-10}" -rss_limit_mb=2048 \
       -max_len=4096 -print_final_stats=1 -artifact_prefix="$build/artifacts/$t-" > "$build/fuzz_$t.log" 2>&1; then
    echo "fuzz_$t FAILED: see $build/fuzz_$t.log and $build/artifacts/"; status=1
  fi
  grep -E "stat::number_of_executed_units|stat::average_exec_per_sec" "$build/fuzz_$t.log" | tr '\n' ' '; echo
  [ "$mode" = ci ] && rm -rf "$corpus"
done
exit $status
