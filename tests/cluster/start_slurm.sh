#!/usr/bin/env bash
# A one-node Slurm for this machine, private to STATE_DIR:   tests/cluster/start_slurm.sh [STATE_DIR]
#
# Installs the Debian packages when missing (slurmctld, slurmd, slurm-client, munge), writes
# STATE_DIR/slurm.conf for this host (its CPUs and memory as `slurmd -C` reports them, one partition
# `local`), creates a munge key in STATE_DIR if there is none, starts munged, slurmctld and slurmd on
# their own socket, ports and pid files, and waits until `sinfo` shows the node idle.  Nothing outside
# STATE_DIR is configured or started: a system munged or Slurm keeps running untouched.
#   source STATE_DIR/env        # SLURM_CONF=STATE_DIR/slurm.conf for sbatch, squeue, sinfo, snakemake
#   tests/cluster/stop_slurm.sh STATE_DIR     # stops exactly the daemons started here (their pid files)
# No accounting database (AccountingStorageType=accounting_storage/none): job status comes from squeue,
# which keeps a finished job for MinJobAge=600 s; every finished job is also written, with its state,
# exit code and times, to STATE_DIR/jobcomp.log (jobcomp/filetxt).  Memory is enforced without cgroups:
# jobacct_gather/linux samples each job's processes every 2 s and OverMemoryKill ends a job above --mem.
set -euo pipefail
STATE=$(mkdir -p "${1:-${TMPDIR:-/tmp}/kirigami-slurm}" && cd "${1:-${TMPDIR:-/tmp}/kirigami-slurm}" && pwd)
log() { echo "start_slurm: $*" >&2; }

need=()
for tool in slurmctld:slurmctld slurmd:slurmd sbatch:slurm-client munged:munge; do
    command -v "${tool%%:*}" >/dev/null 2>&1 || [ -x "/usr/sbin/${tool%%:*}" ] || need+=("${tool#*:}")
done
if [ ${#need[@]} -gt 0 ]; then
    [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1 || { log "missing ${need[*]} and cannot apt-get install them (not root)"; exit 3; }
    log "installing ${need[*]}"
    apt-get update -qq >/dev/null
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi
export PATH="$PATH:/usr/sbin"

if [ -s "$STATE/slurmctld.pid" ] && kill -0 "$(cat "$STATE/slurmctld.pid")" 2>/dev/null; then
    log "already running in $STATE"; exit 0
fi
mkdir -p "$STATE/munge" "$STATE/ctld" "$STATE/spool"
chmod 700 "$STATE/munge"
if [ ! -s "$STATE/munge/munge.key" ]; then
    mungekey --create --keyfile="$STATE/munge/munge.key" 2>/dev/null \
        || dd if=/dev/urandom of="$STATE/munge/munge.key" bs=1024 count=1 status=none
    chmod 400 "$STATE/munge/munge.key"
fi

free_port() { python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
CTLD_PORT=$(free_port)
SLURMD_PORT=$(free_port)
while [ "$SLURMD_PORT" = "$CTLD_PORT" ]; do SLURMD_PORT=$(free_port); done
USER_NAME=$(id -un)
# the node as Slurm sees it: "NodeName=vm CPUs=2 Boards=1 ... RealMemory=24105"
NODE_LINE=$(slurmd -C | head -n 1)
NODE=$(sed -n 's/^NodeName=\([^ ]*\).*/\1/p' <<<"$NODE_LINE")
cat >"$STATE/slurm.conf" <<EOF
# written by tests/cluster/start_slurm.sh: a one-node Slurm private to $STATE
ClusterName=kirigami
SlurmctldHost=$NODE(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=$USER_NAME
SlurmdUser=$USER_NAME
AuthType=auth/munge
AuthInfo=socket=$STATE/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/spool
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/slurmctld.log
SlurmdLogFile=$STATE/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
JobAcctGatherType=jobacct_gather/linux
JobAcctGatherFrequency=task=2
JobAcctGatherParams=OverMemoryKill
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$STATE/jobcomp.log
MinJobAge=600
ReturnToService=2
SchedulerParameters=sched_interval=2
InactiveLimit=0
KillWait=10
$NODE_LINE NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=local Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
sed -i 's/ UpTime=[^ ]*//' "$STATE/slurm.conf"
# A job's own `srun` (snakemake-executor-plugin-slurm-jobstep 0.6.1) runs with every SLURM_* variable
# but the job's identity removed, SLURM_CONF too, and would look for /etc/slurm/slurm.conf: this srun
# first on the PATH puts the private config back.  A real cluster's nodes have their config in place.
mkdir -p "$STATE/bin"
cat >"$STATE/bin/srun" <<EOF
#!/bin/sh
SLURM_CONF=$STATE/slurm.conf exec $(command -v srun) "\$@"
EOF
chmod +x "$STATE/bin/srun"
cat >"$STATE/env" <<EOF
export SLURM_CONF=$STATE/slurm.conf
export PATH="$STATE/bin:\$PATH:/usr/sbin"
EOF
export SLURM_CONF="$STATE/slurm.conf"

munged --force --socket="$STATE/munge/munge.socket" --key-file="$STATE/munge/munge.key" \
    --pid-file="$STATE/munged.pid" --log-file="$STATE/munged.log" --seed-file="$STATE/munge/munged.seed"
slurmctld -f "$SLURM_CONF" -i
slurmd -f "$SLURM_CONF" -N "$NODE"
for _ in $(seq 1 60); do
    state=$(sinfo -h -N -n "$NODE" -o %T 2>/dev/null || true)
    if [ "$state" = idle ]; then
        log "node $NODE idle (partition local; SLURM_CONF=$SLURM_CONF)"
        exit 0
    fi
    sleep 1
done
log "node $NODE not idle after 60 s (sinfo: '${state:-no answer}'); see $STATE/slurmctld.log, $STATE/slurmd.log"
exit 1
