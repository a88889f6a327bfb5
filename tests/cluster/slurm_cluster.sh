#!/usr/bin/env bash
# A real single-host Slurm cluster with munge, from Debian's packages, living in one folder:
# two emulated nodes (n1, n2) of 2 CPUs each, for CTest's fixture. What it takes, as checked on
# Debian 12 (Slurm 22.05, munge 0.5): munged refuses a socket whose folder (or one above it) is
# not searchable by all, so DIR is 0755; two slurmd on one host need distinct NodeNames and
# Ports, a TmpFS each (a config copy per node) and DebugFlags=NO_CONF_HASH;
# SlurmdParameters=config_overrides lets the nodes advertise more CPUs than the host has; the
# daemons are detached from CTest's pipes (setsid, no stdio) or CTest waits on them.
#   slurm_cluster.sh start DIR   starts munged, slurmctld and two slurmd; waits until idle
#   slurm_cluster.sh stop DIR    stops every daemon it started, by pid, and waits for them
# Clients then need SLURM_CONF=DIR/slurm.conf.
set -euo pipefail
action=$1 dir=$2
host=$(hostname -s)

pidof_file() { [ -f "$1" ] && cat "$1" || true; }

stop() {
  [ -f "$dir/slurm.conf" ] && SLURM_CONF=$dir/slurm.conf timeout 10 scontrol shutdown \
    > /dev/null 2>&1 || true
  for f in "$dir"/slurmctld.pid "$dir"/slurmd-n1.pid "$dir"/slurmd-n2.pid "$dir"/munged.pid; do
    pid=$(pidof_file "$f")
    [ -n "$pid" ] || continue
    [ "$(basename "$f")" = munged.pid ] && kill -TERM "$pid" 2> /dev/null || true
    for _ in $(seq 100); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -0 "$pid" 2> /dev/null && kill -KILL "$pid" 2> /dev/null || true
    rm -f "$f"
  done
}

if [ "$action" = stop ]; then
  stop
  echo "slurm: stopped the daemons of $dir"
  exit 0
fi

for tool in munged mungekey slurmctld slurmd sinfo sbatch scontrol; do
  command -v "$tool" > /dev/null || { echo "slurm: $tool is not installed" >&2; exit 1; }
done
stop
rm -rf "$dir"
mkdir -p "$dir"/state "$dir"/tmp-n1 "$dir"/tmp-n2 "$dir"/spool-n1 "$dir"/spool-n2
chmod 0755 "$dir"
mungekey -c -k "$dir/munge.key" > /dev/null
chmod 0600 "$dir/munge.key"
setsid munged -S "$dir/munge.socket" --key-file="$dir/munge.key" --pid-file="$dir/munged.pid" \
  --log-file="$dir/munged.log" --seed-file="$dir/munge.seed" < /dev/null > /dev/null 2>&1
base=$((20000 + $$ % 20000))
conf() {  # $1: the node whose TmpFS the copy names
  cat << CONF
ClusterName=findpath
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$base
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge.socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool-%n
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd-%n.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd-%n.log
TmpFS=$dir/tmp-$1
MailProg=/bin/true
SlurmdParameters=config_overrides
SchedulerParameters=batch_sched_delay=0,sched_min_interval=100000
MinJobAge=600
ReturnToService=2
DebugFlags=NO_CONF_HASH
NodeName=n1 NodeHostname=$host NodeAddr=127.0.0.1 Port=$((base + 1)) CPUs=2 State=UNKNOWN
NodeName=n2 NodeHostname=$host NodeAddr=127.0.0.1 Port=$((base + 2)) CPUs=2 State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
}
conf n1 > "$dir/slurm.conf"
conf n1 > "$dir/slurm-n1.conf"
conf n2 > "$dir/slurm-n2.conf"
export SLURM_CONF=$dir/slurm.conf
setsid slurmctld -i -f "$dir/slurm.conf" < /dev/null > /dev/null 2>&1
for node in n1 n2; do
  setsid slurmd -f "$dir/slurm-$node.conf" -N "$node" < /dev/null > /dev/null 2>&1
done
for _ in $(seq 300); do
  pid=$(pidof_file "$dir/slurmctld.pid")
  if [ -n "$pid" ] && kill -0 "$pid" 2> /dev/null; then
    idle=$(timeout 5 sinfo -h -N -o "%N %t" 2> /dev/null | grep -c " idle" || true)
    [ "$idle" -eq 2 ] && { echo "slurm: 2 nodes idle in $dir"; exit 0; }
  fi
  sleep 0.1
done
echo "slurm: the nodes did not become idle in 30 s; logs in $dir:" >&2
tail -n 5 "$dir"/*.log >&2 || true
stop
exit 1
