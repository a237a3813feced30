#!/usr/bin/env bash
# Start and stop a private single-node Slurm cluster for the farm tests.
#
#   tests/farm/slurm_cluster.sh start DIR
#       Creates DIR if needed and starts its own munged, slurmctld and slurmd
#       with all their state, sockets, PID files and logs under DIR.  Writes
#       DIR/slurm.conf and DIR/env (`source DIR/env` to point sbatch, squeue,
#       scontrol, scancel ... at this cluster).  Waits (SLURM_FIXTURE_TIMEOUT,
#       default 60 s) until the node is idle, then exits 0.
#       On failure: prints one line `SKIP: <reason>` to stdout, stops
#       whatever it started and exits 77 (the CTest/automake "skipped" code).
#
#   tests/farm/slurm_cluster.sh stop DIR
#       Cancels the cluster's jobs, then stops exactly the processes this
#       script started (PIDs recorded in DIR/pids, checked against their start
#       time so a recycled PID is never hit) plus any slurmstepd serving a
#       socket in DIR/spool.  Waits for them to exit.  Never kills by name and
#       never touches anything outside DIR.  Idempotent; always exits 0.
#
# Needs root and Debian's slurm-wlm + munge (tested with Slurm 22.05.8,
# munge 0.5.15).  No accounting daemon: sacct does not work; see
# DIR/jobcomp.log (jobcomp/filetxt) and `scontrol show job` for the outcome of
# finished jobs and array tasks.
#
# Environment knobs:
#   SLURM_FIXTURE_TIMEOUT    seconds to wait for the node to become idle [60]
#   SLURM_FIXTURE_PORT       first of two consecutive TCP ports to use
#                            (SlurmctldPort, SlurmdPort) [a free pair from
#                            SLURM_FIXTURE_PORT_MIN..SLURM_FIXTURE_PORT_MAX]
#   SLURM_FIXTURE_PORT_MIN   [20000]
#   SLURM_FIXTURE_PORT_MAX   [29998]
#   SLURM_FIXTURE_MIN_JOB_AGE  MinJobAge: seconds slurmctld keeps records of
#                            finished jobs / array tasks [300].  Trade-off:
#                            `sbatch --wait` polls after 2 s, 8 s, then every
#                            32 s if MinJobAge > 16 (every 8 s if 5..16, every
#                            2 s if <= 4), but it
#                            only sees the exit code of array tasks whose
#                            records are still there: with a short MinJobAge
#                            an early failed task is purged and `sbatch --wait`
#                            exits 0.  (0 does not mean "never purge" in 22.05;
#                            slurmctld raises it to 2.)

set -u

SKIP_RC=77
ME=${0##*/}

usage() {
    echo "usage: $ME start DIR | stop DIR" >&2
    exit 2
}

# ---------------------------------------------------------------- helpers --

# Field 22 of /proc/PID/stat (start time in clock ticks since boot); empty if
# the process does not exist.  The comm field may contain spaces/parens, so
# cut after the last ')'.
proc_starttime() {
    local s
    s=$(cat "/proc/$1/stat" 2>/dev/null) || return 1
    s=${s##*) }
    # s now starts at field 3 (state); start time is field 22 -> index 19.
    set -- $s
    echo "${20}"
}

proc_state() {
    local s
    s=$(cat "/proc/$1/stat" 2>/dev/null) || return 1
    s=${s##*) }
    echo "${s%% *}"
}

# True while PID runs (a zombie counts as gone: PID 1 here may reap late).
proc_alive() {
    local st
    st=$(proc_state "$1") || return 1
    [ "$st" != Z ] && [ "$st" != X ]
}

# True if PID is alive and is the same process we recorded (start time).
proc_is() {
    local pid=$1 start=$2 now
    proc_alive "$pid" || return 1
    now=$(proc_starttime "$pid") || return 1
    [ "$now" = "$start" ]
}

# Record "NAME PID STARTTIME" in DIR/pids.
record_pid() {
    local name=$1 pid=$2 start
    start=$(proc_starttime "$pid") || return 1
    echo "$name $pid $start" >>"$DIR/pids"
}

# Wait up to $2 seconds for PID file $1 to appear with a live PID; echo it.
wait_pidfile() {
    local f=$1 t=$2 i pid
    for ((i = 0; i < t * 10; i++)); do
        if [ -s "$f" ]; then
            pid=$(tr -dc 0-9 <"$f")
            if [ -n "$pid" ] && proc_alive "$pid"; then
                echo "$pid"
                return 0
            fi
        fi
        sleep 0.1
    done
    return 1
}

# Terminate PID (known to be ours) and wait for it; SIGKILL after $2 s.
terminate() {
    local pid=$1 grace=${2:-15} i
    proc_alive "$pid" || return 0
    kill -TERM "$pid" 2>/dev/null
    for ((i = 0; i < grace * 10; i++)); do
        proc_alive "$pid" || return 0
        sleep 0.1
    done
    kill -KILL "$pid" 2>/dev/null
    for ((i = 0; i < 50; i++)); do
        proc_alive "$pid" || return 0
        sleep 0.1
    done
    return 1
}

last_line() {
    # Last non-empty line of a log file, or a placeholder.
    local l=""
    [ -f "$1" ] && l=$(grep -v '^[[:space:]]*$' "$1" | tail -n 1)
    echo "${l:-no log in $1}"
}

port_in_use() {
    ss -Hltn "sport = :$1" 2>/dev/null | grep -q .
}

pick_ports() {
    local lo=${SLURM_FIXTURE_PORT_MIN:-20000} hi=${SLURM_FIXTURE_PORT_MAX:-29998}
    local n p i
    if [ -n "${SLURM_FIXTURE_PORT:-}" ]; then
        p=$SLURM_FIXTURE_PORT
        if port_in_use "$p" || port_in_use $((p + 1)); then
            return 1
        fi
        echo "$p"
        return 0
    fi
    n=$(((hi - lo) / 2 + 1))
    # Random start so two fixtures started together rarely pick the same pair.
    p=$((lo + 2 * ((RANDOM * 32768 + RANDOM) % n)))
    for ((i = 0; i < n && i < 500; i++)); do
        if ! port_in_use "$p" && ! port_in_use $((p + 1)); then
            echo "$p"
            return 0
        fi
        p=$((p + 2))
        [ "$p" -gt "$hi" ] && p=$lo
    done
    return 1
}

# ------------------------------------------------------------------- stop --

do_stop() {
    [ -d "$DIR" ] || return 0
    local name pid start conf="$DIR/slurm.conf"

    # 1. Cancel the cluster's jobs so no slurmstepd / job process is left.
    if [ -f "$DIR/pids" ] && [ -f "$conf" ] &&
        grep -q '^slurmctld ' "$DIR/pids"; then
        read -r name pid start < <(grep '^slurmctld ' "$DIR/pids")
        if proc_is "$pid" "$start" && command -v squeue >/dev/null; then
            local jobs i
            jobs=$(SLURM_CONF=$conf timeout 10 squeue -h -o %A 2>/dev/null | sort -u)
            if [ -n "$jobs" ]; then
                # shellcheck disable=SC2086
                SLURM_CONF=$conf timeout 10 scancel $jobs >/dev/null 2>&1
                for ((i = 0; i < 100; i++)); do
                    jobs=$(SLURM_CONF=$conf timeout 5 squeue -h -o %A 2>/dev/null)
                    [ -z "$jobs" ] && break
                    sleep 0.1
                done
            fi
        fi
    fi

    # 2. Daemons, in reverse dependency order.
    local d
    for d in slurmd slurmctld munged; do
        [ -f "$DIR/pids" ] || break
        while read -r name pid start; do
            [ "$name" = "$d" ] || continue
            if proc_is "$pid" "$start"; then
                terminate "$pid" 15
            fi
        done < <(grep "^$d " "$DIR/pids")
        # 3. After slurmd: any slurmstepd still serving a socket in our spool.
        if [ "$d" = slurmd ]; then
            stop_stepds
        fi
    done
    # Dead daemons are zombies until PID 1 reaps them (slow in some
    # containers); give it a moment so `ps` afterwards is clean.
    local i left
    for ((i = 0; i < 50; i++)); do
        [ -f "$DIR/pids" ] || break
        left=0
        while read -r name pid start; do
            [ "$(proc_starttime "$pid" 2>/dev/null)" = "$start" ] && left=1
        done <"$DIR/pids"
        [ "$left" = 0 ] && break
        sleep 0.1
    done
    rm -f "$DIR/pids"
    return 0
}

# All descendants of PID (children first listed after parents).
descendants() {
    local -a queue=("$1")
    local p c
    local table
    table=$(ps -e -o pid=,ppid= 2>/dev/null) || return 0
    while [ ${#queue[@]} -gt 0 ]; do
        p=${queue[0]}
        queue=("${queue[@]:1}")
        for c in $(awk -v p="$p" '$2 == p {print $1}' <<<"$table"); do
            echo "$c"
            queue+=("$c")
        done
    done
}

# slurmstepd daemonizes (parent becomes PID 1); find ours by the unix sockets
# it listens on inside DIR/spool.  Normally none is left (jobs are cancelled
# first); this is for a slurmctld that died with jobs running.  Killing a
# slurmstepd does not kill the job it runs, so the job's processes (its
# descendants) are terminated as well.
stop_stepds() {
    local spool="$DIR/spool" pid k start i
    local -a victims=() starts=()
    [ -d "$spool" ] || return 0
    for pid in $(ss -Hxlp 2>/dev/null | grep -F " $spool/" |
        grep -o 'pid=[0-9]*' | cut -d= -f2 | sort -u); do
        [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = slurmstepd ] || continue
        for k in "$pid" $(descendants "$pid"); do
            start=$(proc_starttime "$k") || continue
            victims+=("$k")
            starts+=("$start")
        done
    done
    [ ${#victims[@]} -gt 0 ] || return 0
    for i in "${!victims[@]}"; do
        proc_is "${victims[$i]}" "${starts[$i]}" && kill -TERM "${victims[$i]}" 2>/dev/null
    done
    for ((k = 0; k < 30; k++)); do
        local left=0
        for i in "${!victims[@]}"; do
            proc_is "${victims[$i]}" "${starts[$i]}" && left=1
        done
        [ "$left" = 0 ] && return 0
        sleep 0.1
    done
    for i in "${!victims[@]}"; do
        proc_is "${victims[$i]}" "${starts[$i]}" && kill -KILL "${victims[$i]}" 2>/dev/null
    done
    return 0
}

# ------------------------------------------------------------------ start --

# Stop our own munged again (used before falling back to the system one).
do_stop_munged() {
    local name pid start
    [ -f "$DIR/pids" ] || return 0
    while read -r name pid start; do
        [ "$name" = munged ] && proc_is "$pid" "$start" && terminate "$pid" 5
    done <"$DIR/pids"
    return 0
}

STARTED=0
skip() {
    echo "SKIP: $*"
    if [ "$STARTED" = 1 ]; then
        do_stop
    fi
    exit "$SKIP_RC"
}

do_start() {
    local c
    [ "$(id -u)" = 0 ] || skip "not root"
    for c in sbatch slurmctld slurmd sinfo squeue scontrol scancel; do
        command -v "$c" >/dev/null 2>&1 ||
            skip "$c not installed (apt-get install slurm-wlm munge)"
    done
    for c in munged munge unmunge; do
        command -v "$c" >/dev/null 2>&1 ||
            skip "$c not installed (apt-get install munge)"
    done
    command -v ss >/dev/null 2>&1 || skip "ss not installed (apt-get install iproute2)"

    mkdir -p "$DIR" || skip "cannot create $DIR"
    DIR=$(cd "$DIR" && pwd -P) || skip "cannot enter $DIR"
    # slurmstepd listens on DIR/spool/<node>_<job>.<step>; unix socket paths
    # are limited to 108 bytes and a longer one only fails once jobs run.
    local longest="$DIR/spool/$(hostname -s)_4294967294.4294967294"
    [ ${#longest} -lt 108 ] ||
        skip "DIR path too long for unix sockets (${#longest} > 107 bytes): $DIR"

    # Refuse to start over a cluster that is still running from DIR.
    if [ -f "$DIR/pids" ]; then
        local name pid start
        while read -r name pid start; do
            if proc_is "$pid" "$start"; then
                echo "SKIP: a cluster is already running in $DIR ($name pid $pid); run '$ME stop $DIR' first"
                exit "$SKIP_RC"
            fi
        done <"$DIR/pids"
        rm -f "$DIR/pids"
    fi

    STARTED=1
    # Fresh state every time: this is a test fixture.
    rm -rf "$DIR/state" "$DIR/spool" "$DIR/munge" "$DIR/log" "$DIR/run"
    rm -f "$DIR/slurm.conf" "$DIR/env" "$DIR/jobcomp.log"
    mkdir -p "$DIR/state" "$DIR/spool" "$DIR/log" "$DIR/run" "$DIR/munge" ||
        skip "cannot create directories in $DIR"
    : >"$DIR/pids"

    # --- munge: own instance with own key and socket ---------------------
    local msock="$DIR/munge/munge.socket" authinfo=""
    chmod 0755 "$DIR/munge"
    umask 077
    if ! head -c 1024 /dev/urandom >"$DIR/munge/munge.key"; then
        skip "cannot write $DIR/munge/munge.key"
    fi
    chmod 0400 "$DIR/munge/munge.key"
    umask 022
    # --force: munged insists every parent of its socket is o+x; a DIR made by
    # mktemp -d is 0700.  Everything here runs as root, so that is harmless.
    if munged --force \
        --key-file="$DIR/munge/munge.key" \
        --socket="$msock" \
        --pid-file="$DIR/munge/munged.pid" \
        --log-file="$DIR/munge/munged.log" \
        --seed-file="$DIR/munge/munged.seed" >"$DIR/munge/munged.out" 2>&1 &&
        mpid=$(wait_pidfile "$DIR/munge/munged.pid" 10) &&
        record_pid munged "$mpid" &&
        munge -S "$msock" -n 2>/dev/null | unmunge -S "$msock" >/dev/null 2>&1; then
        authinfo="AuthInfo=socket=$msock"
    elif do_stop_munged && munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
        # Fall back to a system munged that is already running and usable.
        authinfo=""
    else
        skip "munged did not come up: $(last_line "$DIR/munge/munged.log")"
    fi

    # --- slurm.conf -------------------------------------------------------
    local host cpus memkb mem port
    host=$(hostname -s) || skip "hostname -s failed"
    cpus=$(nproc)
    memkb=$(awk '/^MemAvailable:/ {print $2}' /proc/meminfo)
    [ -n "$memkb" ] || memkb=$(awk '/^MemFree:/ {print $2}' /proc/meminfo)
    mem=$((memkb * 8 / 10 / 1024))
    [ "$mem" -ge 1 ] || mem=1
    port=$(pick_ports) || skip "no free TCP port pair for slurmctld/slurmd"

    cat >"$DIR/slurm.conf" <<EOF
# Generated by $ME for a private single-node test cluster.
ClusterName=farmtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
${authinfo}
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/run/slurmctld.pid
SlurmdPidFile=$DIR/run/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$DIR/jobcomp.log
MinJobAge=${SLURM_FIXTURE_MIN_JOB_AGE:-300}
MailProg=/bin/true
SlurmctldTimeout=30
SlurmdTimeout=60
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=main Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF

    cat >"$DIR/env" <<EOF
export SLURM_CONF=$DIR/slurm.conf
export SLURM_FIXTURE_DIR=$DIR
EOF
    export SLURM_CONF="$DIR/slurm.conf"

    # --- daemons ----------------------------------------------------------
    local pid
    if ! slurmctld -f "$SLURM_CONF" >"$DIR/log/slurmctld.out" 2>&1; then
        skip "slurmctld did not come up: $(last_line "$DIR/log/slurmctld.log")"
    fi
    pid=$(wait_pidfile "$DIR/run/slurmctld.pid" 15) ||
        skip "slurmctld did not come up: $(last_line "$DIR/log/slurmctld.log")"
    record_pid slurmctld "$pid"

    if ! slurmd -f "$SLURM_CONF" -N "$host" >"$DIR/log/slurmd.out" 2>&1; then
        skip "slurmd did not come up: $(last_line "$DIR/log/slurmd.log")"
    fi
    pid=$(wait_pidfile "$DIR/run/slurmd.pid" 15) ||
        skip "slurmd did not come up: $(last_line "$DIR/log/slurmd.log")"
    record_pid slurmd "$pid"

    # --- wait for the node to be idle --------------------------------------
    local timeout=${SLURM_FIXTURE_TIMEOUT:-60} t0 state=""
    t0=$SECONDS
    while ((SECONDS - t0 < timeout)); do
        state=$(timeout 5 sinfo -h -o %T 2>/dev/null | head -n 1)
        [ "$state" = idle ] && return 0
        local d
        for d in slurmctld slurmd; do
            read -r _ pid _ < <(grep "^$d " "$DIR/pids")
            proc_alive "$pid" ||
                skip "$d did not come up: $(last_line "$DIR/log/$d.log")"
        done
        sleep 0.2
    done
    skip "node not idle after ${timeout}s (state '${state:-none}'): $(last_line "$DIR/log/slurmctld.log")"
}

# ------------------------------------------------------------------- main --

[ $# -eq 2 ] || usage
DIR=$2
[ -n "$DIR" ] || usage
case $1 in
start) do_start; exit 0 ;;
stop)
    [ -d "$DIR" ] && DIR=$(cd "$DIR" && pwd -P)
    do_stop
    exit 0
    ;;
*) usage ;;
esac
