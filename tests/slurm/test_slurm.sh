#!/usr/bin/env bash
# make test-slurm: the README's Slurm job array (examples/slurm/) on a real Slurm. A single-node
# cluster is started as the current user in a temporary folder (its own munge key and socket,
# slurm.conf, state, spool and logs; free ports), and:
#   1. the 600 runs of tests/slurm/sweep.yaml as 4 array tasks, merged by merge.sh after
#      --dependency=afterok, must give the sweep.csv and sweep.json of a one-machine sweep, byte for byte;
#   2. again, with one task cancelled once its journal holds some rows and then submitted alone:
#      it must resume from its journal (the rows from before the cancel kept, only the rest run),
#      and the merge must again be byte-identical.
# Every daemon it started is stopped by its process id when it ends, failed or not.
# VISFORCE_CLI: the command (default build/visforce; built by `make test-slurm`).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"
cli=$(realpath "${VISFORCE_CLI:-build/visforce}")
sweep=tests/slurm/sweep.yaml
parts=4
runs_per_part=150  # 600 runs, run i in part i mod 4 + 1
cancelled=2        # the task cancelled in the second pass

fail() { echo "test-slurm: FAIL: $*" >&2; exit 1; }
[ -x "$cli" ] || fail "$cli is not an executable (build it, or set VISFORCE_CLI)"
for c in munged slurmctld slurmd sbatch squeue scancel scontrol sinfo python3; do
  command -v "$c" >/dev/null || fail "$c not found: scripts/install-deps.sh installs munge and slurm-wlm"
done

start=$(date +%s%N)
last=$start
lap() {  # how long the step took, and the time so far
  local now
  now=$(date +%s%N)
  awk -v what="$1" -v step=$((now - last)) -v total=$((now - start)) \
    'BEGIN { printf "test-slurm: %-60s %5.1f s (total %5.1f s)\n", what, step / 1e9, total / 1e9 }'
  last=$now
}

tmp=$(mktemp -d "${TMPDIR:-/tmp}/visforce-slurm.XXXXXX")
# munged requires every directory above its socket to be searchable by all.
chmod 755 "$tmp"
daemons=()  # process ids, in the order started
reference=  # the one-machine sweep's, while it runs

stop_daemons() {
  local status=$? pid i
  trap - EXIT
  set +e
  [ -n "$reference" ] && kill -KILL "$reference" 2>/dev/null
  if ((${#daemons[@]} > 1)); then
    # Jobs first (a failed check may leave some running), then whatever of them slurmd still tracks.
    scancel --quiet --user "$(id -un)" 2>/dev/null
    for i in $(seq 50); do [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break; sleep 0.1; done
    for pid in $(scontrol listpids 2>/dev/null | awk 'NR > 1 && $1 ~ /^[0-9]+$/ {print $1}'); do
      kill -KILL "$pid" 2>/dev/null
    done
  fi
  for ((i = ${#daemons[@]} - 1; i >= 0; i--)); do
    pid=${daemons[i]}
    kill -TERM "$pid" 2>/dev/null
    for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.05; done
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  done
  if ((status != 0)); then
    for log in "$tmp"/*.log "$tmp"/jobs/*.out; do
      [ -s "$log" ] && { echo "--- $log (last lines)"; tail -n 15 "$log"; }
    done >&2
  fi
  rm -rf "$tmp"
  exit "$status"
}
trap stop_daemons EXIT
trap 'exit 130' INT  # through the EXIT trap
trap 'exit 143' TERM

# --- munge: its own key, socket, pid, log and seed files, in the foreground so $! is its process id
dd if=/dev/urandom of="$tmp/munge.key" bs=1024 count=1 status=none
chmod 600 "$tmp/munge.key"
munged --foreground --socket="$tmp/munge.socket" --key-file="$tmp/munge.key" \
  --pid-file="$tmp/munged.pid" --log-file="$tmp/munged.log" --seed-file="$tmp/munged.seed" \
  >"$tmp/munged.out" 2>&1 &
daemons+=($!)
for _ in $(seq 100); do [ -S "$tmp/munge.socket" ] && break; sleep 0.05; done
[ -S "$tmp/munge.socket" ] || fail "munged did not start"

# --- slurm.conf: one node (this machine's CPUs and memory), two free ports
mkdir -p "$tmp/state" "$tmp/spool" "$tmp/jobs"
read -r ctld_port slurmd_port < <(python3 -c '
import socket
socks = [socket.socket() for _ in range(2)]
for s in socks: s.bind(("127.0.0.1", 0))
print(*(s.getsockname()[1] for s in socks))')
host=$(hostname -s)
node=$(slurmd -C | head -n 1)  # NodeName=<host> CPUs=... RealMemory=...
cat >"$tmp/slurm.conf" <<EOF
ClusterName=visforce-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$(id -un)
SlurmdUser=$(id -un)
AuthType=auth/munge
AuthInfo=socket=$tmp/munge.socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
KillWait=2
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$tmp/slurm.conf

# The reference, on one machine, while the daemons start.
"$cli" sweep "$sweep" --threads 2 --out "$tmp/one" >"$tmp/one.out" 2>&1 &
reference=$!

slurmctld -D -i >"$tmp/slurmctld.out" 2>&1 &
daemons+=($!)
slurmd -D >"$tmp/slurmd.out" 2>&1 &
daemons+=($!)
for _ in $(seq 300); do
  [ "$(sinfo -h -N -o %T 2>/dev/null)" = idle ] && break
  sleep 0.1
done
[ "$(sinfo -h -N -o %T 2>/dev/null)" = idle ] || fail "the node did not come up idle: $(sinfo -N 2>&1)"
lap "munged, slurmctld and slurmd up, node idle"

# --- helpers
submit() {  # sbatch's job id; the job's output in jobs/JOB_TASK.out (an array's) or jobs/JOB.out
  local id out=%j
  [[ " $* " == *" --array="* ]] && out=%A_%a
  id=$(sbatch --parsable --output="$tmp/jobs/$out.out" "$@") || fail "sbatch $* refused"
  echo "${id%%;*}"
}
wait_jobs() {  # until none of the jobs is pending or running
  for _ in $(seq 3000); do
    [ -z "$(squeue -h -o %i -j "$(IFS=,; echo "$*")" 2>/dev/null)" ] && return 0
    sleep 0.1
  done
  fail "jobs $* still in the queue after 5 minutes: $(squeue 2>&1)"
}
expect_done() {  # every task of the job completed with status 0
  local bad
  bad=$(scontrol -o show job "$1" | grep -v 'JobState=COMPLETED .*ExitCode=0:0' \
    | grep -oE '(JobId|ArrayTaskId|JobState|ExitCode)=[^ ]*' | tr '\n' ' ' || true)
  [ -z "$bad" ] || fail "job $1 did not complete: $bad"
}
rows() { echo $(($(wc -l <"$1") - 1)); }  # complete rows of a journal or sweep.csv (below its header)
same() {  # the merged sweep.csv and sweep.json are the one-machine sweep's, byte for byte
  cmp "$tmp/one/sweep.csv" "$1/sweep.csv" || fail "$1/sweep.csv differs from the one-machine sweep.csv"
  cmp "$tmp/one/sweep.json" "$1/sweep.json" || fail "$1/sweep.json differs from the one-machine sweep.json"
}

wait "$reference" || fail "the one-machine sweep failed: $(cat "$tmp/one.out")"
reference=
[ "$(rows "$tmp/one/sweep.csv")" -eq $((parts * runs_per_part)) ] || fail "$sweep is not of $((parts * runs_per_part)) runs"
lap "one-machine sweep done (600 runs, 2 threads, begun with them)"

# --- 1. the array and its merge
job=$(submit --array=1-$parts --cpus-per-task=1 examples/slurm/sweep-array.sh "$sweep" $parts "$tmp/p1")
merge=$(submit --dependency=afterok:"$job" examples/slurm/merge.sh "$tmp/p1")
wait_jobs "$job" "$merge"
expect_done "$job"
expect_done "$merge"
same "$tmp/p1"
lap "job array of $parts tasks + merge (afterok): byte-identical"

# --- 2. task $cancelled cancelled mid-run, then submitted again alone
job=$(submit --array=1-$parts --cpus-per-task=1 examples/slurm/sweep-array.sh "$sweep" $parts "$tmp/p2")
journal=$tmp/p2/part-$cancelled/sweep.journal
for _ in $(seq 3000); do
  [ -f "$journal" ] && (($(rows "$journal") >= 5)) && break
  sleep 0.02
done
[ -f "$journal" ] && (($(rows "$journal") >= 5)) || fail "task ${job}_$cancelled wrote no rows"
scancel "${job}_$cancelled"
wait_jobs "$job"
# What the cancel left: complete rows only (a row cut short is dropped and run again on resume).
kept=$(rows "$journal")
head -n $((kept + 1)) "$journal" >"$tmp/journal.before"
((kept < runs_per_part)) || fail "task ${job}_$cancelled finished all $runs_per_part runs before its cancel took effect"
[ ! -e "$tmp/p2/part-$cancelled/sweep.csv" ] || fail "the cancelled task wrote its sweep.csv"
scontrol -o show job "${job}_$cancelled" | grep -q 'JobState=CANCELLED' || fail "task ${job}_$cancelled not cancelled"
for i in $(seq $parts); do
  ((i == cancelled)) && continue
  expect_done "${job}_$i"
done
lap "job array, task $cancelled cancelled after $kept of $runs_per_part rows"

again=$(submit --array=$cancelled --cpus-per-task=1 examples/slurm/sweep-array.sh "$sweep" $parts "$tmp/p2")
merge=$(submit --dependency=afterok:"$again" examples/slurm/merge.sh "$tmp/p2")
wait_jobs "$again" "$merge"
expect_done "$again"
expect_done "$merge"
# The rows from before the cancel are still the journal's first lines, and only the rest was run.
cmp -n "$(wc -c <"$tmp/journal.before")" "$tmp/journal.before" "$journal" \
  || fail "the resumed task's journal does not start with the rows from before the cancel"
grep -q "^$runs_per_part runs in sweep.csv ($kept resumed from the journal" "$tmp/jobs/${again}_$cancelled.out" \
  || fail "task $cancelled did not resume $kept rows: $(cat "$tmp/jobs/${again}_$cancelled.out")"
same "$tmp/p2"
lap "task $cancelled submitted again: resumed $kept rows, merge byte-identical"
echo "test-slurm: OK"
