#!/usr/bin/env bash
# A real, throw-away single-node Slurm cluster (Debian's slurm-wlm and munge; installed here with
# apt when missing, as root) runs a small sharded Monte Carlo study through
# tools/slurm_montecarlo.sh (sbatch --array ... --wait, then the merge job); the merged result
# must equal the single-process run. Daemons are started by hand without systemd (munged with its
# own key and socket, slurmctld, slurmd), on free loopback ports, and everything is stopped and
# removed afterwards. Exit 77 (skipped) only when Slurm is missing and cannot be installed
# (not root).
# Usage: test_slurm.sh EZLIFT_BINARY SOURCE_DIR
set -uo pipefail
EZ="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
SRC="$2"

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
  if [ "$(id -u)" -ne 0 ]; then echo "SKIP: slurm-wlm/munge are not installed and this is not root"; exit 77; fi
  echo "installing slurm-wlm munge (Debian packages)"
  export DEBIAN_FRONTEND=noninteractive
  apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null 2>&1 ||
    { apt-get update -qq >/dev/null && apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null; } ||
    { echo "FAIL: cannot install slurm-wlm munge"; exit 1; }
fi
if [ "$(id -u)" -ne 0 ]; then echo "SKIP: the throw-away cluster runs its daemons as root"; exit 77; fi

T=$(mktemp -d /tmp/ezlift-slurm.XXXXXX)
chmod 755 "$T"
pids=()
cleanup() {
  SLURM_CONF="$T/slurm.conf" scontrol shutdown >/dev/null 2>&1 || true
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for _ in $(seq 1 50); do
    alive=0
    for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ $alive -eq 0 ] && break
    sleep 0.1
  done
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  [ -f "$T/munged.pid" ] && kill "$(cat "$T/munged.pid")" 2>/dev/null || true
  rm -rf "$T"
}
trap cleanup EXIT

free_port() {
  python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()'
}

# ---- munge: private key, socket and state ----
mkdir -p "$T/munge" "$T/state" "$T/spool" "$T/study"
chmod 755 "$T/munge"
dd if=/dev/urandom of="$T/munge.key" bs=1024 count=1 status=none
chmod 600 "$T/munge.key"
munged --force --key-file="$T/munge.key" --socket="$T/munge/munge.socket" --pid-file="$T/munged.pid" \
  --log-file="$T/munged.log" --seed-file="$T/munged.seed" || { echo "FAIL: munged did not start"; cat "$T/munged.log"; exit 1; }

# ---- slurm.conf for one node on 127.0.0.1 ----
node_line=$(slurmd -C | head -1)
node=$(echo "$node_line" | sed 's/^NodeName=\([^ ]*\).*/\1/')
cat >"$T/slurm.conf" <<EOF
ClusterName=ezlifttest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$T/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
ReturnToService=2
MinJobAge=5
SchedulerType=sched/builtin
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
$node_line NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$T/slurm.conf"
slurmctld -D -c -f "$SLURM_CONF" >"$T/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$node" >"$T/slurmd.out" 2>&1 &
pids+=($!)
state=""
for _ in $(seq 1 300); do
  state=$(sinfo -h -o %T 2>/dev/null | head -1)
  [ "$state" = "idle" ] && break
  sleep 0.1
done
if [ "$state" != "idle" ]; then
  echo "FAIL: the node did not become idle (state '$state')"
  tail -5 "$T/slurmctld.log" "$T/slurmd.log" "$T/slurmctld.out" "$T/slurmd.out" 2>/dev/null
  exit 1
fi

# ---- the study: 3 shards on Slurm vs one process ----
PROTO=(--zones 4,8 --scenarios 3 --budgets 100,300 --iterations --filter-budget 150
       --planners rrtstar,rrtstar+discrete --checkers analytic)
pass=0
fail=0
start=$(date +%s.%N)
if bash "$SRC/tools/slurm_montecarlo.sh" --shards 3 --out "$T/study" --ezlift "$EZ" --wait -- "${PROTO[@]}"; then
  pass=$((pass + 1))
else
  echo "FAIL: the Slurm study failed"; tail -5 "$T"/study/slurm-*.log "$T/slurmctld.log" 2>/dev/null; fail=$((fail + 1))
fi
echo "slurm study: $(python3 -c "import sys; print(round($(date +%s.%N) - $start, 1))") s"
for i in 0 1 2; do
  [ -f "$T/study/shard-$i/trials.jsonl" ] && pass=$((pass + 1)) || { echo "FAIL: shard $i wrote no trials"; fail=$((fail + 1)); }
done
"$EZ" montecarlo "${PROTO[@]}" --out "$T/single" --quiet
if python3 "$SRC/tests/cli/compare_studies.py" "$T/single" "$T/study/merged"; then
  pass=$((pass + 1))
else
  echo "FAIL: merged Slurm shards differ from the single-process run"; fail=$((fail + 1))
fi
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
