#!/usr/bin/env bash
# A throwaway one-node Slurm cluster on localhost for the batch tests (Debian's slurm-wlm and munge):
#   one_node_cluster.sh start DIR   -> munged, slurmctld and slurmd running from DIR; prints
#                                      `export SLURM_CONF=DIR/slurm.conf` once the node is idle
#   one_node_cluster.sh stop DIR    -> stops them
# Exits 77 (ctest's "skipped") with the reason when the daemons are missing or cannot start.
set -uo pipefail
cmd="${1:?start|stop}"
dir="$(mkdir -p "${2:?DIR}" && cd "$2" && pwd)"

skip() { echo "SKIPPED: $*" >&2; "$0" stop "$dir" >/dev/null 2>&1; exit 77; }

if [ "$cmd" = stop ]; then
  for pidfile in "$dir"/slurmd.pid "$dir"/slurmctld.pid "$dir"/munged.pid; do
    [ -f "$pidfile" ] && kill "$(cat "$pidfile")" 2>/dev/null
  done
  sleep 1
  for pidfile in "$dir"/slurmd.pid "$dir"/slurmctld.pid "$dir"/munged.pid; do
    [ -f "$pidfile" ] && kill -9 "$(cat "$pidfile")" 2>/dev/null
    rm -f "$pidfile"
  done
  exit 0
fi

for tool in munged mungekey slurmctld slurmd sbatch sinfo; do
  command -v "$tool" >/dev/null 2>&1 || [ -x "/usr/sbin/$tool" ] || skip "$tool is not installed (Debian's slurm-wlm and munge; scripts/setup.sh test installs them)"
done
[ "$(id -u)" -eq 0 ] || skip "the test cluster runs its daemons as root, and this user is $(id -un)"
export PATH="$PATH:/usr/sbin"
host="$(hostname -s)"
mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
chmod 700 "$dir/munge"

# MUNGE: a fresh key and a private socket, so the test never touches a real installation.
rm -f "$dir/munge/munge.key"
mungekey --create --keyfile="$dir/munge/munge.key" >/dev/null 2>&1 \
  || dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 2>/dev/null
chmod 400 "$dir/munge/munge.key"
munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
  --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munge/munge.seed" \
  || skip "munged did not start: $(tail -n 3 "$dir/munged.log" 2>/dev/null)"

ports=$((20000 + $$ % 20000))
cat > "$dir/slurm.conf" <<CONF
ClusterName=restocktest
SlurmctldHost=$host
SlurmctldPort=$ports
SlurmdPort=$((ports + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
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
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
SchedulerType=sched/backfill
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=restock Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"
slurmctld -c -f "$SLURM_CONF" || skip "slurmctld did not start: $(tail -n 3 "$dir/slurmctld.log" 2>/dev/null)"
slurmd -f "$SLURM_CONF" || skip "slurmd did not start: $(tail -n 3 "$dir/slurmd.log" 2>/dev/null)"
for _ in $(seq 60); do
  state="$(sinfo -h -n "$host" -o %t 2>/dev/null)"
  case "$state" in idle*|mix*|alloc*) echo "export SLURM_CONF=$SLURM_CONF"; exit 0 ;; esac
  sleep 1
done
skip "the node never became idle (state '${state:-none}'): $(tail -n 3 "$dir/slurmd.log" 2>/dev/null)"
