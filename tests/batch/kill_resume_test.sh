#!/usr/bin/env bash
# tests/batch/kill_resume_test.sh PHONG WORKDIR — issue 20's "nothing lost": a shard killed with SIGKILL at
# random moments, several times, then finished with --resume, writes exactly the files of an uninterrupted
# run, with no partial or stray file (no temporary left, every manifest line whole, one line per view).
set -euo pipefail
phong=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

# A dataset large enough that a kill lands mid-run: 3 jobs, 68 views, colour + depth + ids.
cat >"$work/pair.json" <<'JSON'
{"image": {"width": 320, "height": 240},
 "objects": [{"mesh": {"primitive": "torus", "segments": 96, "rings": 48}, "transform": {"translate": [-1, 0, 0]}},
             {"mesh": {"primitive": "sphere", "segments": 96, "rings": 48}, "transform": {"translate": [1, 0, 0]}}]}
JSON
cat >"$work/jobs.jsonl" <<'JSON'
{"id": "a", "scene": "pair.json", "orbit": {"count": 40, "elevation": [0, 60]}, "aovs": ["color", "depth", "object_id"]}
{"id": "b", "scene": "pair.json", "orbit": {"count": 16, "elevation": 30}, "render": {"shading": "gouraud"}, "aovs": ["color", "normal"]}
{"id": "c", "scene": "pair.json", "orbit": {"count": 12, "elevation": [10, 20]}, "aovs": ["color", "triangle_id"]}
JSON

start=$(date +%s%N)
"$phong" batch "$work/jobs.jsonl" -o "$work/whole" --progress none 2>/dev/null || fail "the uninterrupted run failed"
took_ms=$(( ($(date +%s%N) - start) / 1000000 ))

# Kill after random fractions (fixed seed: reproducible) of a third of the uninterrupted run's time, so that
# every kill lands mid-run on a fast machine or a slow one.
RANDOM=20
kills=0
for round in 1 2 3 4 5; do
  "$phong" batch "$work/jobs.jsonl" -o "$work/killed" --resume --progress none 2>/dev/null &
  pid=$!
  wait_ms=$(( took_ms * (RANDOM % 100 + 1) / 300 ))
  sleep "$((wait_ms / 1000)).$(printf %03d $((wait_ms % 1000)))"
  if kill -9 "$pid" 2>/dev/null; then kills=$((kills + 1)); fi
  wait "$pid" 2>/dev/null || true
done
[ "$kills" -ge 2 ] || fail "only $kills of 5 runs were still running when killed: the dataset is too small for this machine"
"$phong" batch "$work/jobs.jsonl" -o "$work/killed" --resume --progress none 2>"$work/resume.log" ||
  { cat "$work/resume.log" >&2; fail "the resumed run failed"; }

diff -r -x manifest "$work/whole" "$work/killed" >/dev/null || fail "the resumed dataset differs from the uninterrupted one: $(diff -rq -x manifest "$work/whole" "$work/killed" | head -3)"
stray=$(find "$work/killed" -name '.*' -type f)
[ -z "$stray" ] || fail "stray files: $stray"
/usr/bin/python3 - "$work" <<'PY' || exit 1
import json, sys
work = sys.argv[1]
def lines(folder):
    out = []
    for l in open(f"{work}/{folder}/manifest/0-of-1.jsonl"):
        j = json.loads(l)  # a cut line would fail here
        j.pop("ms", None)
        out.append(json.dumps(j, sort_keys=True))
    return sorted(out)
whole, killed = lines("whole"), lines("killed")
if whole != killed:
    print(f"FAIL: the manifests differ: {len(whole)} lines against {len(killed)}", file=sys.stderr)
    sys.exit(1)
PY
echo "kill_resume_test: $kills kills, resumed to the uninterrupted run's files"
