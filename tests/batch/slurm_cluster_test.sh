#!/bin/bash
# tests/batch/slurm_cluster_test.sh PHONG_BIN WORKDIR — issue 20: `phong batch` under a real Slurm job array.
#
# Starts a one-node Slurm cluster on this machine (munged, slurmctld and slurmd from Debian's munge, slurmctld
# and slurmd packages), submits deploy/slurm/render-array.sbatch as a 4-task array over a dataset the test
# writes (3 jobs, 12 views: a job's views end up split between tasks), waits for it, and checks the union of
# the four shards' outputs against one unsharded `PHONG_BIN batch` run:
#   - every file outside OUT/manifest/ byte for byte, and no file more or less (a stray temporary is a failure);
#   - the lines of OUT/manifest/*.jsonl as a multiset, with their timing fields removed: the manifests' names
#     and milliseconds may differ, but a view missing or done twice may not.
# The cluster lives in a temporary directory (its munge key, slurm.conf, state, spool and logs) and listens
# on free ports, not Slurm's defaults, so a system Slurm or a second run of this test is not disturbed; the
# clients find it through SLURM_CONF. Every daemon the test started is stopped on exit, whatever happened
# (trap EXIT), and the test fails if any of them, or any process of the job, is still running afterwards.
# If the cluster cannot be started the test fails (never skips) with the reason and the daemons' logs, which
# are also kept in WORKDIR/cluster-logs/.
#
# Runs as root: slurmd starts job steps as the submitting user, and the cluster's SlurmUser is root.
# PHONG_BIN is anything with `phong batch`'s command line; tests/batch/batch_standin.py proves the harness.
set -u

phong=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
sbatch_script=$here/../../deploy/slurm/render-array.sbatch
tasks=4
start_seconds=$SECONDS

say() { echo "slurm_cluster_test: $*"; }
fail() { echo "slurm_cluster_test: FAIL: $*" >&2; exit 1; }
# DAEMON exited: fails with the last fatal or error line of its logs as the reason.
exited() {
  fail "$1 exited at start: $(cat "$cluster/$1".*log 2>/dev/null | grep -iE 'fatal|error' | tail -n 1) (logs follow)"
}

# ---- preconditions -------------------------------------------------------------------------------------------
[ "$(id -u)" = 0 ] || fail "must run as root (uid $(id -u)): slurmd starts job steps as the submitting user and the test cluster's SlurmUser is root"
missing=""
for tool in munged munge unmunge slurmctld slurmd sbatch sinfo scontrol scancel; do
  command -v "$tool" >/dev/null || missing="$missing $tool"
done
[ -z "$missing" ] || fail "not installed:$missing (Debian packages munge slurmctld slurmd slurm-client: make deps)"
[ -x "$phong" ] || fail "no program at $phong"
[ -r "$sbatch_script" ] || fail "no $sbatch_script"
# The test's own environment must not steer the clients to another cluster or partition (it may itself run
# inside a Slurm job): every SLURM_*, SBATCH_* and similar input variable goes.
for v in $(compgen -e); do
  case $v in SLURM_* | SBATCH_* | SALLOC_* | SRUN_* | SQUEUE_* | SINFO_* | SCONTROL_* | JOB_COMPLETION_INDEX) unset "$v" ;; esac
done

rm -rf "$work" && mkdir -p "$work/logs" || fail "cannot create $work"
work=$(cd "$work" && pwd)
# A short path under /tmp: a Unix socket's path is limited to 108 bytes, and munged wants every directory
# above its socket searchable by all.
cluster=$(mktemp -d /tmp/phong-slurm.XXXXXX) || fail "mktemp failed"
chmod 755 "$cluster"
marker="PHONG_SLURM_TEST=$cluster"  # in the environment of the daemons and the job: what cleanup looks for

# ---- cleanup: whatever happens, nothing of the cluster is left running ---------------------------------------
daemon_pids=""
job_id=""

# The processes this test started, still running: the daemons and slurmstepd (their command lines name the
# cluster's directory), and the job's processes (they carry the marker in their environment).
leftovers() {
  local p
  for p in /proc/[0-9]*; do
    p=${p#/proc/}
    [ "$p" = $$ ] && continue
    if grep -qF "$cluster" "/proc/$p/cmdline" 2>/dev/null || grep -qzxF "$marker" "/proc/$p/environ" 2>/dev/null; then
      echo "$p"
    fi
  done
}

stop_pid() {  # PID: SIGTERM, up to 10 s, then SIGKILL
  local i
  kill -TERM "$1" 2>/dev/null || return 0
  for i in $(seq 100); do kill -0 "$1" 2>/dev/null || return 0; sleep 0.1; done
  kill -KILL "$1" 2>/dev/null
}

# On a failure: the daemons' logs if the cluster or the job failed, the tasks' if the job or the comparison did.
phase=setup
print_logs() {
  local f logs=""
  case $phase in cluster) logs="$cluster/*.log" ;; job) logs="$cluster/*.log $work/logs/*" ;; compare) logs="$work/logs/*" ;; esac
  for f in $logs; do
    [ -f "$f" ] || continue
    echo "---- $f (last 40 lines)"; tail -n 40 "$f"
  done
}

cleanup() {
  local status=$? p left
  trap - EXIT
  set +e
  if [ -n "$job_id" ]; then
    scancel "$job_id" 2>/dev/null
    for p in $(seq 50); do
      scontrol -o show job "$job_id" 2>/dev/null | grep -qE 'JobState=(PENDING|RUNNING|COMPLETING|CONFIGURING)' || break
      sleep 0.2
    done
  fi
  # slurmd before slurmctld (it reports to it), munged last (both authenticate through it).
  for p in $daemon_pids; do stop_pid "$p"; done
  for p in $daemon_pids; do wait "$p" 2>/dev/null; done
  left=$(leftovers)
  if [ -n "$left" ]; then
    echo "slurm_cluster_test: FAIL: still running after the cluster was stopped:" >&2
    for p in $left; do ps -o pid=,args= -p "$p" >&2; kill -KILL "$p" 2>/dev/null; done
    status=1
  fi
  if [ "$status" != 0 ]; then
    print_logs >&2
    mkdir -p "$work/cluster-logs" && cp "$cluster"/*.log "$cluster"/slurm.conf "$work/cluster-logs/" 2>/dev/null
  fi
  rm -rf "$cluster"
  say "$([ "$status" = 0 ] && echo passed || echo failed) in $((SECONDS - start_seconds)) s"
  exit "$status"
}
trap cleanup EXIT
for signal in INT TERM HUP; do trap "fail 'stopped by SIG$signal'" "$signal"; done

# ---- the dataset and the one-process run ---------------------------------------------------------------------
# Three tiny scenes (primitives, no mesh files), 4 + 5 + 3 views: 3 jobs over 4 shards, so however phong
# divides them, some job's views are split between shards (and both write its cameras.json).
mkdir -p "$work/data"
cat >"$work/data/sphere.json" <<'EOF'
{"image": {"width": 64, "height": 48, "background": [0.1, 0.1, 0.2]},
 "materials": {"red": {"diffuse": [0.8, 0.2, 0.1], "specular": [0.5, 0.5, 0.5], "shininess": 20}},
 "objects": [{"mesh": {"primitive": "sphere", "segments": 16, "rings": 8}, "material": "red"}]}
EOF
cat >"$work/data/cube.json" <<'EOF'
{"image": {"width": 48, "height": 48},
 "objects": [{"mesh": {"primitive": "cube"}, "transform": {"rotate": [0, 30, 0]}}]}
EOF
cat >"$work/data/pair.json" <<'EOF'
{"image": {"width": 64, "height": 40},
 "objects": [{"mesh": {"primitive": "torus"}, "transform": {"translate": [-1, 0, 0]}},
             {"mesh": {"primitive": "sphere"}, "transform": {"translate": [1, 0, 0]}}]}
EOF
cat >"$work/data/jobs.jsonl" <<'EOF'
{"id": "sphere", "scene": "sphere.json", "orbit": {"count": 4, "elevation": [15, 45], "distance": "auto"}}
{"id": "cube", "scene": "cube.json", "orbit": {"count": 5, "elevation": [15, 45], "distance": "auto"}, "aovs": ["color", "depth", "object_id"]}
{"id": "pair", "scene": "pair.json", "orbit": {"count": 3, "elevation": [30, 30], "distance": "auto"}}
EOF
expected_views="sphere:4 cube:5 pair:3"

say "one-process run"
(cd "$work" && timeout 120 "$phong" batch data/jobs.jsonl -o one-process --progress none) >"$work/logs/one-process.out" 2>&1 ||
  { cat "$work/logs/one-process.out" >&2; fail "the one-process run failed: $phong batch data/jobs.jsonl -o one-process"; }

# ---- the cluster ---------------------------------------------------------------------------------------------
# Two free TCP ports (none listening in /proc/net/tcp*), away from Slurm's 6817/6818.
listening() {
  local f local_address state
  for f in /proc/net/tcp /proc/net/tcp6; do
    [ -r "$f" ] || continue
    while read -r _ local_address _ state _; do
      [ "$state" = 0A ] && echo $((16#${local_address##*:}))
    done < <(tail -n +2 "$f")
  done
}
busy=" $(listening | tr '\n' ' ') "
free_port() {
  local p
  while :; do
    p=$((20000 + RANDOM % 30000))
    case "$busy" in *" $p "*) ;; *) busy="$busy$p "; echo "$p"; return ;; esac
  done
}
phase=cluster
ctld_port=$(free_port)
slurmd_port=$(free_port)

# The node as slurmd sees this machine (slurmd -C: CPUs, sockets, cores, threads), with less memory than it
# has: nothing here asks for memory. slurmd finds its node by this host's name (NodeHostname).
hardware=$(slurmd -C 2>/dev/null | head -n 1)
topology=""
for key in CPUs Boards SocketsPerBoard CoresPerSocket ThreadsPerCore; do
  value=$(echo "$hardware" | tr ' ' '\n' | sed -n "s/^$key=//p")
  [ -n "$value" ] || fail "slurmd -C did not report $key: '$hardware'"
  topology="$topology $key=$value"
done
memory=$(echo "$hardware" | tr ' ' '\n' | sed -n 's/^RealMemory=//p')
memory=$(( ${memory:-1024} < 1024 ? ${memory:-1024} : 1024 ))
host=$(hostname -s)

mkdir -p "$cluster/state" "$cluster/spool"
dd if=/dev/urandom of="$cluster/munge.key" bs=1024 count=1 status=none && chmod 600 "$cluster/munge.key" ||
  fail "cannot write a munge key in $cluster"
: >"$cluster/plugstack.conf"  # no SPANK plugins: not /etc/slurm's
cat >"$cluster/slurm.conf" <<EOF
# A one-node test cluster, written by tests/batch/slurm_cluster_test.sh (Slurm 22.05, Debian 12).
ClusterName=phongtest
SlurmctldHost=localhost
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$cluster/munge.socket
StateSaveLocation=$cluster/state
SlurmdSpoolDir=$cluster/spool
SlurmctldPidFile=$cluster/slurmctld.pid
SlurmdPidFile=$cluster/slurmd.pid
SlurmctldLogFile=$cluster/slurmctld.log
SlurmdLogFile=$cluster/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
PlugStackConfig=$cluster/plugstack.conf
MailProg=/bin/true
# No cgroups, no accounting daemon, no MPI: processes tracked by their parent, tasks not bound.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
ReturnToService=2
KillWait=5
NodeName=phongnode NodeHostname=$host NodeAddr=127.0.0.1$topology RealMemory=$memory State=UNKNOWN
PartitionName=phong Nodes=phongnode Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$cluster/slurm.conf

# Each daemon in the foreground, as a child of this script (no systemd, no init scripts): its pid is $!.
# munged in the foreground logs to its stderr.
say "starting munged, slurmctld (port $ctld_port), slurmd (port $slurmd_port) in $cluster"
env "$marker" munged --foreground --socket="$cluster/munge.socket" --key-file="$cluster/munge.key" \
  --pid-file="$cluster/munged.pid" --seed-file="$cluster/munged.seed" --log-file="$cluster/munged.log" \
  >>"$cluster/munged.log" 2>&1 &
munged_pid=$!
daemon_pids=$munged_pid
deadline=$((SECONDS + 10))
until munge -n -S "$cluster/munge.socket" 2>/dev/null | unmunge -S "$cluster/munge.socket" >/dev/null 2>&1; do
  kill -0 "$munged_pid" 2>/dev/null || exited munged
  [ $SECONDS -lt $deadline ] || fail "munged did not answer on $cluster/munge.socket within 10 s"
  sleep 0.1
done

env "$marker" slurmctld -D -f "$SLURM_CONF" >>"$cluster/slurmctld.stderr.log" 2>&1 &
ctld_pid=$!
env "$marker" slurmd -D -f "$SLURM_CONF" >>"$cluster/slurmd.stderr.log" 2>&1 &
slurmd_pid=$!
daemon_pids="$slurmd_pid $ctld_pid $munged_pid"

deadline=$((SECONDS + 30))
while :; do
  kill -0 "$ctld_pid" 2>/dev/null || exited slurmctld
  kill -0 "$slurmd_pid" 2>/dev/null || exited slurmd
  # sinfo only once slurmctld listens: before, it retries for seconds.
  state="slurmctld not listening on port $ctld_port"
  if listening | grep -qx "$ctld_port"; then
    state=$(sinfo -h -N -n phongnode -o %T 2>&1)
    [ "$state" = idle ] && break
  fi
  [ $SECONDS -lt $deadline ] || fail "node phongnode not idle within 30 s (sinfo: '$state')"
  sleep 0.2
done
say "cluster up in $((SECONDS - start_seconds)) s"

# ---- the job array -------------------------------------------------------------------------------------------
phase=job
# The sbatch script as a user submits it, with the array, CPUs and time given on the command line (they
# override its #SBATCH lines); PHONG names the program, the marker rides along in the job's environment.
job_id=$(cd "$work" && PHONG="$phong" sbatch --parsable --array=0-$((tasks - 1)) --cpus-per-task=1 --time=5 \
  --job-name=phong-test --output="$work/logs/task-%a.out" --export="ALL,$marker" \
  "$sbatch_script" data/jobs.jsonl sharded 2>&1) || fail "sbatch refused the job: $job_id"
job_id=${job_id%%;*}
say "submitted job array $job_id ($tasks tasks)"

deadline=$((SECONDS + 120))
while :; do
  states=$(scontrol -o show job "$job_id" 2>&1) || fail "scontrol show job $job_id: $states"
  # Each task, once started, is its own record (ArrayTaskId=I); pending ones share one (ArrayTaskId=1-3).
  records=$(echo "$states" | grep -oE 'ArrayTaskId=[0-9]+ ' | wc -l)
  active=$(echo "$states" | grep -cE 'JobState=(PENDING|CONFIGURING|RUNNING|COMPLETING|SUSPENDED|REQUEUED|RESIZING|SIGNALING|STAGE_OUT)')
  [ "$records" = "$tasks" ] && [ "$active" = 0 ] && break
  [ $SECONDS -lt $deadline ] || fail "job array $job_id not finished within 120 s: $(echo "$states" | grep -oE 'ArrayTaskId=[^ ]+ |JobState=[^ ]+' | tr '\n' ' ')"
  sleep 0.5
done
bad=$(echo "$states" | grep -vE 'JobState=COMPLETED .*ExitCode=0:0' | grep -oE 'ArrayTaskId=[^ ]+|JobState=[^ ]+|ExitCode=[^ ]+' | tr '\n' ' ')
[ -z "$bad" ] || fail "tasks of job array $job_id failed: $bad"
say "job array done in $((SECONDS - start_seconds)) s"

# ---- the union of the shards against the one-process run -----------------------------------------------------
phase=compare
ref=$work/one-process
out=$work/sharded
for jv in $expected_views; do
  id=${jv%:*}
  [ -f "$ref/$id/cameras.json" ] || fail "the one-process run wrote no $id/cameras.json"
  for v in $(seq 0 $((${jv#*:} - 1))); do
    [ -f "$ref/$id/$(printf %04d "$v").png" ] || fail "the one-process run wrote no $id/$(printf %04d "$v").png"
  done
done

files() { (cd "$1" && find . -path ./manifest -prune -o \( -type f -o -type l \) -print | LC_ALL=C sort); }
files "$ref" >"$work/files.one-process"
files "$out" >"$work/files.sharded"
diff -u "$work/files.one-process" "$work/files.sharded" >"$work/files.diff" ||
  { cat "$work/files.diff" >&2; fail "the shards wrote other files than the one-process run (- one process, + shards)"; }
while read -r f; do
  cmp -s "$ref/$f" "$out/$f" || fail "${f#./} differs between the one-process run and the shards"
done <"$work/files.one-process"

# The manifests' lines, each with its keys sorted and the timing fields ("ms", "*_ms", "seconds", "elapsed")
# removed at any depth, as a sorted list: a set that keeps duplicates.
manifest_lines() {
  /usr/bin/python3 - "$1" <<'EOF'
import glob, json, os, sys
TIMING = {"ms", "seconds", "elapsed"}
def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items() if k not in TIMING and not k.endswith("_ms")}
    return [strip(x) for x in v] if isinstance(v, list) else v
lines = []
for path in sorted(glob.glob(os.path.join(sys.argv[1], "manifest", "*.jsonl"))):
    for n, line in enumerate(open(path), 1):
        if line.strip():
            try:
                lines.append(json.dumps(strip(json.loads(line)), sort_keys=True))
            except ValueError as e:
                sys.exit(f"{path}:{n}: not JSON: {e}")
print("\n".join(sorted(lines)))
EOF
}
manifest_lines "$ref" >"$work/manifest.one-process" || fail "the one-process run's manifest is unreadable"
manifest_lines "$out" >"$work/manifest.sharded" || fail "the shards' manifests are unreadable"
views=$(grep -c . "$work/manifest.one-process")
[ "$views" = 12 ] || fail "the one-process manifest has $views lines, not one per view (12)"
diff -u "$work/manifest.one-process" "$work/manifest.sharded" >"$work/manifest.diff" ||
  { cat "$work/manifest.diff" >&2; fail "the shards' manifest lines differ from the one-process run's (- one process, + shards)"; }
manifests=$(find "$out/manifest" -name '*.jsonl' | wc -l)
[ "$manifests" = "$tasks" ] || fail "$manifests manifest files from $tasks shards"

say "$(wc -l <"$work/files.one-process") files and $views manifest lines of $tasks shards identical to the one-process run"
