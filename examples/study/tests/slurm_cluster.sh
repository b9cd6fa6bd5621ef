#!/bin/bash
# The study on a real Slurm scheduler (issue 24): installs Debian's slurm-wlm and munge when they are
# missing, starts a private single-node cluster (munged, slurmctld, slurmd: its own slurm.conf, munge
# key and socket, ports and state under WORKDIR), submits the tiny grid with the documented command
# (examples/study/slurm-submit.sh) from outside the repository with a relative --out, cancels one
# running task, checks that the merge runs, refuses the incomplete shards and names them, resubmits the
# task as documented, and checks that the merged CSV holds every unit exactly once with values equal
# to a single-process run's. Stops only the daemons it started (by their pids).
#   tests/slurm_cluster.sh WORKDIR RENDERER SCENE_DIR
# Runs only with RECTSAMPLE_SLURM_TEST=1 (scripts/test.sh sets it); skips (exit 77) otherwise, or
# when it is not root, or cannot install or start Slurm.
set -euo pipefail
SECONDS=0
skip() { echo "SKIPPED: the real-Slurm study test: $*"; exit 77; }
fail() { echo "FAILED: $*" >&2; exit 1; }
say() { printf '[slurm-test %3ds] %s\n' "$SECONDS" "$*"; }

[ $# -eq 3 ] || { echo "usage: $0 WORKDIR RENDERER SCENE_DIR" >&2; exit 2; }
[ "${RECTSAMPLE_SLURM_TEST:-0}" = 1 ] || skip "not asked for (RECTSAMPLE_SLURM_TEST=1 runs it; scripts/test.sh does, as root)"
[ "$(id -u)" = 0 ] || skip "needs root (it installs slurm-wlm and munge and runs slurmd)"
here=$(cd "$(dirname "$0")/.." && pwd)   # examples/study
repo=$(cd "$here/../.." && pwd)
W=$(realpath -m "$1") RENDERER=$(realpath "$2") SCENES=$(realpath "$3")
[ -x "$RENDERER" ] || fail "renderer not found: $RENDERER"

# ---------------------------------------------------------------- install (Debian's packages)
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null \
   || ! command -v sbatch >/dev/null; then
  command -v apt-get >/dev/null || skip "slurm-wlm and munge are not installed and there is no apt-get"
  say "installing slurm-wlm and munge (apt-get)"
  export DEBIAN_FRONTEND=noninteractive
  if ! timeout 600 apt-get install -y -q --no-install-recommends slurm-wlm munge >"${TMPDIR:-/tmp}/slurm-test-apt.log" 2>&1; then
    timeout 300 apt-get update -q >>"${TMPDIR:-/tmp}/slurm-test-apt.log" 2>&1 || true
    timeout 600 apt-get install -y -q --no-install-recommends slurm-wlm munge >>"${TMPDIR:-/tmp}/slurm-test-apt.log" 2>&1 \
      || skip "apt-get could not install slurm-wlm and munge (log: ${TMPDIR:-/tmp}/slurm-test-apt.log)"
  fi
fi
id munge >/dev/null 2>&1 || skip "the munge package created no munge user"
say "$(slurmctld -V), $(munged -V 2>&1 | head -1)"

# ---------------------------------------------------------------- a private cluster
# daemons left by an earlier run of this test that was killed (a CTest timeout): stop those only, by
# the pids they wrote under WORKDIR, when their command line names WORKDIR
for pidfile in "$W/slurmd.pid" "$W/slurmctld.pid" "$W/munge/munged.pid"; do
  p=$(cat "$pidfile" 2>/dev/null || true)
  if [ -n "$p" ] && tr '\0' ' ' <"/proc/$p/cmdline" 2>/dev/null | grep -qF "$W/"; then
    echo "stopping pid $p left by an earlier run ($pidfile)"
    kill -TERM "$p" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.2; done
    kill -KILL "$p" 2>/dev/null || true
  fi
done
rm -rf "$W"
mkdir -p "$W"/{munge,state,slurmd,user}
PIDS=()
cleanup() {
  set +e
  if [ -n "${SLURM_CONF:-}" ] && [ ${#PIDS[@]} -gt 0 ]; then
    scancel --quiet --user=root >/dev/null 2>&1
    for _ in $(seq 50); do [ -z "$(squeue -h 2>/dev/null)" ] && break; sleep 0.2; done
  fi
  for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do
    p=${PIDS[i]}
    kill -TERM "$p" 2>/dev/null || continue
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.2; done
    kill -KILL "$p" 2>/dev/null
  done
  [ ${#PIDS[@]} -gt 0 ] && say "stopped the daemons it started (pids ${PIDS[*]})"
}
trap cleanup EXIT

M="$W/munge"
chown munge: "$M"; chmod 0700 "$M"
dd if=/dev/urandom of="$M/munge.key" bs=1024 count=1 status=none
chown munge: "$M/munge.key"; chmod 0400 "$M/munge.key"
setpriv --reuid=munge --regid=munge --init-groups munged -F --force --key-file="$M/munge.key" \
  --socket="$M/munge.socket" --pid-file="$M/munged.pid" --log-file="$M/munged.log" --seed-file="$M/munged.seed" \
  >"$M/munged.out" 2>&1 &
PIDS+=($!)
for _ in $(seq 100); do [ -S "$M/munge.socket" ] && break; sleep 0.1; done
munge -S "$M/munge.socket" -n | unmunge -S "$M/munge.socket" >/dev/null 2>&1 \
  || { cat "$M/munged.log" >&2 2>/dev/null; skip "munged did not start (log above)"; }

port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
port=$((20000 + RANDOM % 20000))
while ! port_free "$port" || ! port_free $((port + 1)); do port=$((port + 2)); done
host=$(hostname -s)
cpus=$(nproc)
cat > "$W/slurm.conf" <<EOF
# a private single-node cluster for examples/study/tests/slurm_cluster.sh
ClusterName=rsstudy-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$M/munge.socket
StateSaveLocation=$W/state
SlurmdSpoolDir=$W/slurmd
SlurmctldPidFile=$W/slurmctld.pid
SlurmdPidFile=$W/slurmd.pid
SlurmctldLogFile=$W/slurmctld.log
SlurmdLogFile=$W/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
MpiDefault=none
ReturnToService=2
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/filetxt
JobCompLoc=$W/jobcomp.txt
KillWait=5
MinJobAge=600
MailProg=/bin/true
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=30 State=UP
EOF
export SLURM_CONF="$W/slurm.conf"
slurmctld -D -f "$SLURM_CONF" >"$W/slurmctld.out" 2>&1 &
PIDS+=($!)
slurmd -D -f "$SLURM_CONF" >"$W/slurmd.out" 2>&1 &
PIDS+=($!)
state=""
for _ in $(seq 150); do
  state=$(sinfo -h -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.2
done
if [ "$state" != idle ]; then
  tail -5 "$W/slurmctld.log" "$W/slurmd.log" >&2 2>/dev/null || true
  fail "the node is not idle after 30 s (state '$state'); logs above"
fi
say "cluster up: $(sinfo -h -o '%P %D node %N, %c CPUs, %T') (slurm.conf in $W)"

# ---------------------------------------------------------------- helpers
job_state() { scontrol show job "$1" -o 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -1 | cut -d= -f2; }
wait_ended() {  # job id, timeout s: wait until the job (every task of an array) has ended
  local t0=$SECONDS s
  while [ $((SECONDS - t0)) -lt "$2" ]; do
    s=$(squeue -h -j "$1" -o %T 2>/dev/null || true)
    [ -z "$s" ] && return 0
    sleep 0.5
  done
  squeue >&2; fail "job $1 still queued or running after $2 s"
}
study_args=(--renderer "$RENDERER" --scene-dir "$SCENES" --scenes size16,tiny)

# ---------------------------------------------------------------- the single-process run
say "single-process run of the tiny grid (the values the cluster must reproduce)"
"$here/rectsample-study" --scale tiny --threads 1 --out "$W/single" --no-report "${study_args[@]}" 2>"$W/single.log" \
  || { cat "$W/single.log" >&2; fail "the single-process run failed"; }
touch "$W/start-stamp"

# ---------------------------------------------------------------- submit, as documented
cd "$W/user"   # not the repository; --out relative to here, and not there yet
say "submit: examples/study/slurm-submit.sh --scale tiny --out run --shards 3 --cpus-per-task 1 --time 10 -- ${study_args[*]}"
"$here/slurm-submit.sh" --scale tiny --out run --shards 3 --cpus-per-task 1 --time 10 -- "${study_args[@]}" \
  | tee "$W/submit.out"
array=$(head -1 run/array-jobs) merge1=$(head -1 run/merge-jobs)
[ -n "$array" ] && [ -n "$merge1" ] || fail "no job ids in run/array-jobs, run/merge-jobs"
# a shard that does not exist is refused before anything is queued
if "$here/slurm-submit.sh" --out run --resubmit 4 2>"$W/bad-resubmit.err"; then fail "--resubmit 4 of 3 was accepted"; fi
grep -q "shard 4 is not in 1..3" "$W/bad-resubmit.err" || fail "--resubmit 4: $(cat "$W/bad-resubmit.err")"

# cancel one task while it runs, after it wrote at least one unit
victim="" rows=0 t0=$SECONDS
while [ -z "$victim" ] && [ $((SECONDS - t0)) -lt 180 ]; do
  for k in 1 2 3; do
    [ "$(squeue -h -j "${array}_$k" -o %T 2>/dev/null || true)" = RUNNING ] || continue
    csv="run/shard-$k/study.csv"
    [ -f "$csv" ] || continue
    rows=$(($(wc -l <"$csv") - 1))
    if [ "$rows" -ge 1 ] && [ "$rows" -lt 10 ]; then victim=$k; break; fi
  done
  [ -n "$victim" ] || sleep 0.2
done
[ -n "$victim" ] || { squeue >&2; fail "no task was seen running with units written within 180 s"; }
scancel "${array}_$victim"
say "cancelled task ${array}_$victim while it ran ($rows unit(s) in its CSV)"
wait_ended "$array" 300
wait_ended "$merge1" 300
say "array ended; merge job $merge1: $(job_state "$merge1")"
[ "$(job_state "$merge1")" = FAILED ] || fail "the merge of incomplete shards did not fail: $(job_state "$merge1")"
log=$(ls run/logs/merge-"$merge1".log)
grep -q "shard $victim/3: [0-9]* of [0-9]* unit(s) missing" "$log" || { cat "$log" >&2; fail "the refused merge does not name shard $victim"; }
grep -q "merge refused" "$log" || fail "the merge log does not say it refused"
[ ! -e run/report/study.md ] && [ ! -e run/merged.csv ] || fail "a report or merged CSV was written from incomplete shards"
say "the merge of incomplete shards was refused; its log:"
sed 's/^/    | /' "$log" | head -30
for k in 1 2 3; do
  ls run/logs/shard-"$k"-*.log >/dev/null 2>&1 || fail "no log for task $k in run/logs (the log folder must exist before the tasks start)"
done

# ---------------------------------------------------------------- resubmit the cancelled task, as documented
say "resubmit: examples/study/slurm-submit.sh --out run --resubmit $victim"
"$here/slurm-submit.sh" --out run --resubmit "$victim" | tee -a "$W/submit.out"
array2=$(sed -n 2p run/array-jobs) merge2=$(sed -n 2p run/merge-jobs)
wait_ended "$array2" 300
wait_ended "$merge2" 300
say "resubmitted task $array2: $(job_state "$array2"); merge $merge2: $(job_state "$merge2")"
[ "$(job_state "$merge2")" = COMPLETED ] || { cat run/logs/merge-"$merge2".log >&2; fail "the second merge did not complete"; }
grep -q ", [1-9][0-9]* already in" run/logs/shard-"$victim"-"$array2".log \
  || { cat run/logs/shard-"$victim"-"$array2".log >&2; fail "the resubmitted task did not resume its CSV"; }
grep -h "units in this shard" run/logs/shard-"$victim"-"$array2".log | sed 's/^/    | /'
"$here/rectsample-study" progress run | sed 's/^/    | /'

# ---------------------------------------------------------------- the merged CSV against the single run
[ -f run/report/study.md ] || fail "no report in run/report/"
grep -q PARTIAL run/report/study.md && fail "the final report says PARTIAL"
if [ -n "$(find "$repo/docs/results" -newer "$W/start-stamp" 2>/dev/null)" ]; then
  fail "the cluster run wrote into the repository's docs/results"
fi
/usr/bin/python3 - "$W" "$here" <<'EOF'
import json, os, sys
import pandas as pd
W, here = sys.argv[1], sys.argv[2]
sys.path.insert(0, here)
from rsstudy.common import TIMING_COLUMNS
from rsstudy.grid import key_columns, units, unit_key
merged = os.path.join(W, "user", "run", "merged.csv")
rec = json.load(open(os.path.join(W, "user", "run", "merged.grid.json")))
m = pd.read_csv(merged, dtype=str, keep_default_na=False)
s = pd.read_csv(os.path.join(W, "single", "study.csv"), dtype=str, keep_default_na=False)
cols = key_columns(rec["grid"])
keys = [unit_key(r, cols) for _, r in m.iterrows()]
grid_keys = [unit_key(u, cols) for u in units(rec["grid"])]
assert len(keys) == len(set(keys)), "a unit appears twice in the merged CSV"
assert sorted(keys) == sorted(grid_keys), "the merged CSV is not the grid"
det = [c for c in m.columns if c not in TIMING_COLUMNS]
assert list(m.columns) == list(s.columns)
a, b = m[det].reset_index(drop=True), s[det].reset_index(drop=True)
assert a.equals(b), "merged CSV differs from the single-process run:\n" + str(a.compare(b))
print(f"    | merged.csv: {len(m)} units, every unit of the grid exactly once, {len(det)} non-timing columns "
      f"identical to the single-process run's (timing columns: {', '.join(c for c in m.columns if c in TIMING_COLUMNS)})")
t = pd.to_numeric(m["render_s"])
print(f"    | time per unit (render_s): mean {t.mean():.3f} s, min {t.min():.3f} s, max {t.max():.3f} s; "
      f"single-process run: {pd.to_numeric(s['render_s']).mean():.3f} s")
EOF

# ---------------------------------------------------------------- the figures: how the shards balanced
say "tasks (jobcomp/filetxt):"
/usr/bin/python3 - "$W/jobcomp.txt" "$W/user/run" <<'EOF'
import datetime, os, re, sys
import pandas as pd
run = sys.argv[2]
def secs(f):
    try:
        a, b = (datetime.datetime.fromisoformat(f[k]) for k in ("StartTime", "EndTime"))
        return (b - a).total_seconds()
    except (KeyError, ValueError):
        return float("nan")
wall = {}
for line in open(sys.argv[1]):
    f = dict(re.findall(r"(\w+)=(\S*)", line))
    if f.get("ArrayTaskId"):
        name = f"{f['ArrayJobId']}_{f['ArrayTaskId']}"
        k = int(f["ArrayTaskId"])
        log = os.path.join(run, "logs", f"shard-{k}-{f['ArrayJobId']}.log")
        m = re.search(r"(\d+) units in this shard \(\d+/\d+\), (\d+) already in .*, (\d+) to run",
                      open(log).read()) if os.path.exists(log) else None
        note = f"shard {k}/3, {m.group(2)} unit(s) already done, {m.group(3)} to run" if m else ""
        if f["JobState"] == "COMPLETED" and m:
            wall.setdefault(k, []).append((secs(f), int(m.group(3))))
        elif f["JobState"] == "CANCELLED":
            note += " (cancelled by the test)"
    else:
        name, note = f.get("JobId", "?"), f.get("Name", "")
    print(f"    | job {name:>6} {f.get('JobState', '?'):10s} {secs(f):4.0f} s  exit {f.get('ExitCode', '?'):4s} {note}")
for k in sorted(wall):
    c = pd.read_csv(os.path.join(run, f"shard-{k}", "study.csv"))
    s, n = wall[k][-1]
    print(f"    | shard {k}/3: {len(c)} units; its last task ran {n} in {s:.0f} s ({s / max(n, 1):.2f} s per unit, "
          f"wall: Python, renders, EXR reads); {int(c['n'].sum())} light samples per point in all")
EOF
say "PASSED in ${SECONDS} s"
