# shellcheck shell=bash
# Sourced by the tests of deploy/slurm (after bus_test_lib.sh, so inside netns_run.sh with $dir
# and $pids): starts munged, slurmctld and slurmd on localhost with a configuration of their
# own in $dir (SLURM_CONF exported), waits for the node to be idle. They stop with the test.
# slurm_wait JOB... waits until none of the jobs is queued or running.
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

slurm_wait() {
  local jobs
  jobs=$(IFS=,; echo "$*")
  for _ in $(seq 1200); do
    [[ -z "$(squeue --noheader --jobs="$jobs" 2>/dev/null)" ]] && return 0
    sleep 0.5
  done
  echo "slurm jobs $jobs still queued after 10 min" >&2
  return 1
}
