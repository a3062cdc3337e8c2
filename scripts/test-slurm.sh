#!/usr/bin/env bash
# Tests the Slurm path for real: munge, slurmctld and slurmd started on localhost (one node, every core),
# the tests' small sweep submitted by `solo12_experiment --slurm` as a job array, waited for (sbatch --wait)
# and merged. Needs root: it installs Debian's slurm-wlm and munge if missing and starts the daemons.
# Exit 77 (a skipped test for CTest) when not root.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=$(realpath "${1:-build}")
if [ "$(id -u)" != 0 ]; then echo "the Slurm test needs root (it starts munge and the Slurm daemons): skipped"; exit 77; fi
if ! command -v slurmctld > /dev/null || ! command -v munged > /dev/null; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q slurm-wlm munge > /dev/null
fi

# munge: a key, then the daemon
if [ ! -s /etc/munge/munge.key ]; then
  mkdir -p /etc/munge
  dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key 2> /dev/null
fi
chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
mkdir -p /run/munge /var/lib/munge /var/log/munge && chown munge:munge /run/munge /var/lib/munge /var/log/munge
pgrep -x munged > /dev/null || runuser -u munge -- munged

# one node: this machine
host=$(hostname -s)
mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
cat > /etc/slurm/slurm.conf <<CONF
ClusterName=solo12
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=solo12 Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
pgrep -x slurmctld > /dev/null || slurmctld
pgrep -x slurmd > /dev/null || slurmd
for _ in $(seq 60); do
  sinfo -h -o %T 2> /dev/null | grep -qE "idle|mixed|alloc" && break
  sleep 1
done
sinfo

# the sweep as a job array, merged
out=$(mktemp -d)/tiny
"$build_dir"/bin/solo12_experiment tests/experiments/data/tiny-sweep.yaml --slurm --out "$out"
rows=$(tail -n +2 "$out/results.csv" | wc -l)
[ "$rows" = 2 ] || { echo "expected 2 merged runs, got $rows"; exit 1; }
if grep -q "not run" "$out/results.csv"; then echo "a run is missing from the merge"; exit 1; fi
ls "$out"/slurm-*_0.out "$out"/slurm-*_1.out > /dev/null
echo "Slurm job array of $rows runs: submitted, waited for and merged in $out"
