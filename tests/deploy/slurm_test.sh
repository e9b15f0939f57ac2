#!/usr/bin/env bash
# deploy/slurm on a real one-node Slurm: munged, slurmctld and slurmd started here on
# localhost with a configuration of their own (in a private network namespace, so their ports
# clash with nothing), torn down after. Submits a 2-shard `uvd batch` array and its summary
# over a small uvd-sim dataset with deploy/slurm/submit.sh, waits, and checks the per-episode
# outputs equal an unsharded run's byte for byte and the summary lists the same episodes.
# Needs root (the daemons), Debian's slurm-wlm and munge. Usage: slurm_test.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin=$(realpath "$1")
source=$(realpath "$2")
source "$source/tests/e2e/bus_test_lib.sh" slurm_test.sh /tmp/uvd_slurm.XXXXXX
chmod 755 "$dir"

# Slurm resolves host names with AI_ADDRCONFIG, which drops 127.0.0.1 when the namespace has
# no other IPv4 address: give loopback one more (a documentation address; the namespace has no
# other interface, so nothing leaves it).
ip addr add 192.0.2.1/32 dev lo

# munge, with its own key, socket and files.
mkdir -p "$dir/munge"
chmod 700 "$dir/munge"
head -c 1024 /dev/urandom >"$dir/munge/munge.key"
chmod 600 "$dir/munge/munge.key"
munged --force --foreground --socket="$dir/munge/munge.sock" --key-file="$dir/munge/munge.key" \
  --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" \
  --seed-file="$dir/munge/munged.seed" >"$dir/munge/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [[ -S "$dir/munge/munge.sock" ]] && break; sleep 0.1; done

host=$(hostname -s)
cpus=$(nproc)
mkdir -p "$dir/state" "$dir/spool"
export SLURM_CONF="$dir/slurm.conf"
cat >"$SLURM_CONF" <<CONF
ClusterName=uvdtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.sock
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -D -i -f "$SLURM_CONF" >"$dir/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$host" >"$dir/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  sinfo --noheader --format=%t 2>/dev/null | grep -q idle && break
  sleep 0.2
done
sinfo --noheader --format=%t | grep -q idle ||
  { echo "slurm did not come up"; cat "$dir"/slurm*.log; exit 1; }
echo "slurm: node $host idle ($cpus CPUs)"

"$bin/uvd-sim" generate --tasks light_switch,microwave --seeds 3 --timing regular \
  --format mp4 --out "$dir/data" --quiet
"$bin/uvd" batch manifest "$dir/data" --out "$dir/manifest.tsv"
"$bin/uvd" batch run --quiet --manifest "$dir/manifest.tsv" --out "$dir/unsharded"

read -r _ array _ summary < <(UVD_BIN="$bin/uvd" "$source/deploy/slurm/submit.sh" \
  "$dir/manifest.tsv" "$dir/sharded" 2)
echo "submitted array $array and summary $summary"
for _ in $(seq 600); do
  [[ -z "$(squeue --noheader --jobs="$array,$summary" 2>/dev/null)" ]] && break
  sleep 0.5
done
cat "$dir"/sharded/slurm/*.out
[[ -f "$dir/sharded/index.json" ]] ||
  { echo "the summary job wrote no index"; tail -n 20 "$dir"/slurm*.log; exit 1; }
ls "$dir/sharded/shards"
[[ -f "$dir/sharded/shards/shard-0-of-2.json" && -f "$dir/sharded/shards/shard-1-of-2.json" ]] ||
  { echo "not both shards ran"; exit 1; }

episodes=$(ls "$dir/unsharded/episodes" | wc -l)
((episodes == 6)) || { echo "expected 6 episodes, got $episodes"; exit 1; }
diff -r -x record.json "$dir/unsharded/episodes" "$dir/sharded/episodes"
"$bin/uvd" batch summary --out "$dir/unsharded" >/dev/null
# The index without the shard and wall-time columns: equal.
cut -d, -f1-5,8- "$dir/unsharded/index.csv" >"$dir/unsharded.csv"
cut -d, -f1-5,8- "$dir/sharded/index.csv" >"$dir/sharded.csv"
diff "$dir/unsharded.csv" "$dir/sharded.csv"
grep -c ",ok," "$dir/sharded/index.csv" | grep -qx 6 || { echo "not all episodes ok"; exit 1; }
echo "slurm_test: ok ($episodes episodes, 2 array tasks, summary equal to the unsharded run)"
