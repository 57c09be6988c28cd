#!/bin/bash
# Integration test (CTest label slurm): a single-node Slurm cluster on localhost runs a sweep as a
# 2-task job array plus the dependent merge + report job (scripts/slurm/submit.sh); the merged
# results must equal an unsharded run's. Installs slurm-wlm and munge when missing (root), starts
# munged, slurmctld and slurmd in a scratch folder, and stops them on every exit.
#   tests/slurm/slurm_sweep_test.sh IHMBENCH_BINARY REPO_ROOT
set -euo pipefail
ihmbench=$(realpath "$1")
root=$(realpath "$2")
scratch=$(mktemp -d /tmp/ihm-slurm.XXXXXX)
chmod 755 "$scratch"
conf=$scratch/slurm.conf
export SLURM_CONF=$conf
export IHMBENCH=$ihmbench

fail() { echo "slurm test: $*" >&2; exit 1; }

cleanup() {
  scontrol shutdown >/dev/null 2>&1 || true
  sleep 1
  [ -f "$scratch/slurmd.pid" ] && kill "$(cat "$scratch/slurmd.pid")" 2>/dev/null || true
  [ -f "$scratch/slurmctld.pid" ] && kill "$(cat "$scratch/slurmctld.pid")" 2>/dev/null || true
  [ -f "$scratch/munge/munged.pid" ] && kill "$(cat "$scratch/munge/munged.pid")" 2>/dev/null || true
  rm -rf "$scratch"
}
trap cleanup EXIT

if [ "$(id -u)" -ne 0 ]; then
  echo "slurm test: skipped: needs root (to install and start munge and slurm)"
  exit 77
fi
missing=()
for p in slurm-wlm munge; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "slurm test: installing ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# munge: a key, and the daemon as the munge user with its socket in the scratch folder.
[ -f /etc/munge/munge.key ] || { mungekey --create >/dev/null 2>&1 || create-munge-key -f >/dev/null; }
chown munge:munge /etc/munge/munge.key
chmod 400 /etc/munge/munge.key
mkdir -p "$scratch/munge"
chown munge:munge "$scratch/munge"
chmod 755 "$scratch/munge"
export MUNGE_SOCKET=$scratch/munge/munge.socket
runuser -u munge -- munged --socket="$MUNGE_SOCKET" --pid-file="$scratch/munge/munged.pid" \
  --log-file="$scratch/munge/munged.log" --seed-file="$scratch/munge/seed" --force
for _ in $(seq 50); do [ -S "$MUNGE_SOCKET" ] && break; sleep 0.1; done
[ -S "$MUNGE_SOCKET" ] || fail "munged did not start: $(cat "$scratch/munge/munged.log" 2>/dev/null)"

host=$(hostname -s)
cpus=$(nproc)
cat >"$conf" <<CONF
ClusterName=ihmtest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$MUNGE_SOCKET
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
StateSaveLocation=$scratch/state
SlurmdSpoolDir=$scratch/spool
SlurmctldPidFile=$scratch/slurmctld.pid
SlurmdPidFile=$scratch/slurmd.pid
SlurmctldLogFile=$scratch/slurmctld.log
SlurmdLogFile=$scratch/slurmd.log
SlurmctldPort=16817
SlurmdPort=16818
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
mkdir -p "$scratch/state" "$scratch/spool"
slurmctld -f "$conf"
slurmd -f "$conf"
for _ in $(seq 100); do sinfo -h -o %T 2>/dev/null | grep -qE '^idle' && break; sleep 0.2; done
sinfo -h -o %T | grep -qE '^idle' || fail "the node did not come up: $(tail -5 "$scratch/slurmctld.log" "$scratch/slurmd.log")"

# A small suite: two tasks, one strategy, one trial each — two shards of one trial.
suite=$scratch/suite.json
cat >"$suite" <<SUITE
{"format": "ihmbench.suite/1", "name": "slurm-test", "trials": 1,
 "task_paths": ["$root/scenes/tasks"],
 "entries": [{"tasks": ["primitives/009_gelatin_box/pivot-30", "primitives/011_banana/pivot-30"],
              "scene": "$root/scenes/open_air.json", "strategies": ["hold"]}]}
SUITE
out=$scratch/out
(cd "$scratch" && "$root/scripts/slurm/submit.sh" "$suite" "$out" 2)
for _ in $(seq 600); do
  [ -z "$(squeue -h 2>/dev/null)" ] && break
  sleep 0.5
done
[ -z "$(squeue -h)" ] || fail "jobs still queued after 5 minutes: $(squeue)"
[ -f "$out/merged/results.jsonl" ] || fail "no merged results; job output: $(cat "$out"/*.out 2>/dev/null)"
[ -f "$out/report/index.html" ] || fail "no report"

"$ihmbench" sweep "$suite" --out "$scratch/unsharded" >/dev/null 2>&1
"$ihmbench" compare "$out/merged/results.jsonl" "$scratch/unsharded/results.jsonl"
echo "slurm test: a 2-shard array sweep and its merge equal the unsharded sweep"
