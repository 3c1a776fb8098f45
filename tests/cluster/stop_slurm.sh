#!/usr/bin/env bash
# Stop the one-node Slurm that tests/cluster/start_slurm.sh started:   tests/cluster/stop_slurm.sh [STATE_DIR]
# Only the daemons named by STATE_DIR's pid files, and only while their command line still names that
# STATE_DIR (a pid reused by another process is left alone): slurmd, slurmctld, then munged.
set -uo pipefail
STATE=${1:-${TMPDIR:-/tmp}/kirigami-slurm}
[ -d "$STATE" ] || { echo "stop_slurm: no state dir $STATE" >&2; exit 0; }
STATE=$(cd "$STATE" && pwd)

stop() {  # stop NAME PIDFILE
    local pid
    [ -s "$2" ] || return 0
    pid=$(cat "$2")
    if kill -0 "$pid" 2>/dev/null && tr '\0' ' ' <"/proc/$pid/cmdline" | grep -qF "$STATE"; then
        kill -TERM "$pid"
        for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
        kill -0 "$pid" 2>/dev/null && kill -KILL "$pid"
        echo "stop_slurm: stopped $1 ($pid)" >&2
    fi
    rm -f "$2"
}
stop slurmd "$STATE/slurmd.pid"
stop slurmctld "$STATE/slurmctld.pid"
stop munged "$STATE/munged.pid"
