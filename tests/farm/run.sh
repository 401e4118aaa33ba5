#!/usr/bin/env bash
# The farm test: proves the README's Slurm recipe ("Splitting a frame across machines") on a real
# one-node Slurm cluster. It brings up munged, slurmctld and slurmd (Debian's munge, slurmctld and
# slurmd, installed when missing) on 127.0.0.1 with free local ports, everything they keep (key,
# socket, config, state, spool, logs, pid files) in one temporary folder; takes the job script and
# the assembly command from README.md as they are written; submits the script with sbatch; waits for
# the array; assembles the crops with oiiotool; and checks that the frame equals the single-machine
# render bit for bit. It stops the daemons it started (by their pid files) and removes the folder,
# however it ends.
#   tests/farm/run.sh [SLRENDER]
# SLRENDER defaults to build/bin/slrender. Runs as root (the cluster's SlurmUser is root). Every
# failure, the cluster not starting included, exits 1 with the reason and the daemons' last log
# lines; the test never skips.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
slrender="${1:-$root/build/bin/slrender}"
(($# <= 1)) || { echo "usage: tests/farm/run.sh [SLRENDER]" >&2; exit 2; }

say() { echo "farm test: $*"; }
# Fails before the cluster exists: no logs to show yet.
die() { echo "farm test: FAILED, $*" >&2; exit 1; }

[ -x "$slrender" ] || die "no slrender at $slrender (build it first)"
slrender="$(realpath "$slrender")"
[ "$(id -u)" -eq 0 ] || die "the cluster runs as root (SlurmUser=root): run this as root"
source "$root/tools/packages.sh"
install_missing "${mortar_farm_packages[@]}" openimageio-tools bc ||
    die "could not install ${mortar_farm_packages[*]} (tools/packages.sh)"
for prog in munged mungekey munge unmunge slurmctld slurmd sbatch squeue scontrol sinfo scancel oiiotool idiff bc; do
    command -v "$prog" >/dev/null || die "$prog is not installed"
done

# ---- The scratch folder. munged wants its socket's folders searchable by everyone.
work="$(mktemp -d /tmp/mortar-farm.XXXXXX)"
chmod 755 "$work"
mkdir -p "$work/munge" "$work/slurm/state" "$work/slurm/spool" "$work/job/build/bin"
chmod 700 "$work/slurm/state" "$work/slurm/spool"
conf="$work/slurm/slurm.conf"
export SLURM_CONF="$conf"
job_id=""

# Each daemon, with the pid file it writes and the pid the shell started it as (the same process:
# all three run in the foreground, in the background of this shell).
declare -A pid_file=([munged]="$work/munge/munged.pid" [slurmctld]="$work/slurm/slurmctld.pid"
                     [slurmd]="$work/slurm/slurmd.pid")
declare -A started=()

# The daemons' last words: munged's (in the foreground it logs to stderr), each Slurm daemon's log
# file or, when it stopped before opening it, its stderr, and the job's output.
show_logs() {
    local f name
    for name in slurmctld slurmd; do
        if [ -s "$work/slurm/$name.log" ]; then set -- "$@" "$work/slurm/$name.log"; else set -- "$@" "$work/slurm/$name.out"; fi
    done
    for f in "$work/munge/munged.out" "$@" "$work"/job/slurm-*.out; do
        [ -s "$f" ] || continue
        echo "---- ${f#"$work"/} (last 25 lines)" >&2
        tail -n 25 "$f" >&2
    done
}
# Fails once the cluster is being set up: the reason, then what the daemons said.
fail() {
    echo "farm test: FAILED, $*" >&2
    if [ -n "$(daemon_pid slurmctld)" ]; then
        echo "---- sinfo, squeue" >&2
        timeout 10 sinfo -N -o '%N %T %E' >&2 2>&1 || true
        timeout 10 squeue -o '%i %T %R' >&2 2>&1 || true
    fi
    show_logs
    exit 1
}

# The pid of a daemon this test started, or nothing: from its pid file, else from the shell's $!;
# only while that process is alive and is the program it should be.
daemon_pid() {
    local name="$1" pid=""
    [ -s "${pid_file[$name]}" ] && pid="$(tr -dc 0-9 < "${pid_file[$name]}")"
    [ -n "$pid" ] || pid="${started[$name]-}"
    [ -n "$pid" ] && [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$name" ] && echo "$pid"
    return 0
}
stop_daemon() {
    local name="$1" pid i
    pid="$(daemon_pid "$name")"
    [ -n "$pid" ] || return 0
    kill -TERM "$pid" 2>/dev/null || return 0
    for ((i = 0; i < 100; i++)); do
        kill -0 "$pid" 2>/dev/null || return 0
        sleep 0.1
    done
    echo "farm test: $name (pid $pid) ignored SIGTERM for 10 s, killing it" >&2
    kill -KILL "$pid" 2>/dev/null || true
}
cleanup() {
    local status=$? i
    trap - EXIT INT TERM
    # A job still queued or running (after a failure) is cancelled while its slurmd can end it:
    # done when the controller has let it go and no step's socket is left in slurmd's spool.
    if [ -n "$job_id" ] && [ -n "$(daemon_pid slurmctld)" ]; then
        scancel "$job_id" 2>/dev/null || true
        for ((i = 0; i < 150; i++)); do
            [ -z "$(squeue -h -j "$job_id" 2>/dev/null)" ] &&
                [ -z "$(find "$work/slurm/spool" -type s 2>/dev/null)" ] && break
            sleep 0.2
        done
    fi
    stop_daemon slurmd
    stop_daemon slurmctld
    stop_daemon munged
    # Last, a process that still has this run's SLURM_CONF (which sbatch passed on to the job) is a
    # job step that outlived its slurmd. Nothing started from here on gets the variable.
    unset SLURM_CONF
    local env pid
    for env in /proc/[0-9]*/environ; do
        pid="${env#/proc/}" && pid="${pid%/environ}"
        [ "$pid" != "$$" ] && grep -qzxF "SLURM_CONF=$conf" "$env" 2>/dev/null || continue
        echo "farm test: killing pid $pid ($(cat "/proc/$pid/comm" 2>/dev/null)), left over from the job" >&2
        kill -KILL "$pid" 2>/dev/null || true
    done
    cd /
    rm -rf "$work"
    exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# A local TCP port nothing has bound (no entry in /proc/net/tcp{,6}), other than those in $@.
free_port() {
    local port i
    for ((i = 0; i < 200; i++)); do
        port=$((20000 + RANDOM % 40000))
        [[ " $* " == *" $port "* ]] && continue
        grep -qiE "^ *[0-9]+: [0-9A-F]+:$(printf '%04X' "$port") " /proc/net/tcp /proc/net/tcp6 2>/dev/null ||
            { echo "$port"; return 0; }
    done
    fail "found no free local port"
}
# Waits up to $1 seconds for the command after it to succeed, failing early with $2 when one of the
# daemons has died.
wait_for() {
    local seconds="$1" what="$2" deadline=$((SECONDS + $1)) name
    shift 2
    until "$@" >/dev/null 2>&1; do
        for name in "${!started[@]}"; do
            [ -n "$(daemon_pid "$name")" ] || fail "$name exited while waiting for $what"
        done
        ((SECONDS < deadline)) || fail "no $what after $seconds s"
        sleep 0.5
    done
}

t0=$SECONDS
# The daemons run in the scratch folder, so that nothing they start holds the caller's.
cd "$work"
# ---- munge: a key of its own, and a daemon on its own socket.
mungekey --create --keyfile="$work/munge/munge.key" || fail "mungekey could not create a key"
munged --foreground --key-file="$work/munge/munge.key" --socket="$work/munge/munge.socket" \
    --pid-file="${pid_file[munged]}" --log-file="$work/munge/munged.log" \
    --seed-file="$work/munge/munged.seed" > "$work/munge/munged.out" 2>&1 &
started[munged]=$!
munge_works() { munge -n -S "$work/munge/munge.socket" | unmunge -S "$work/munge/munge.socket"; }
wait_for 20 "munge credential from munged" munge_works

# ---- Slurm: a controller and one node, both on 127.0.0.1.
# The node as slurmd sees the hardware, at 127.0.0.1.
node_line="$(slurmd -C | sed -n 1p)"
[[ "$node_line" =~ ^NodeName=([^ ]+)\  ]] || fail "slurmd -C said: $node_line"
host="${BASH_REMATCH[1]}"
ctld_port="$(free_port)"
slurmd_port="$(free_port "$ctld_port")"
cat > "$conf" <<EOF
# Written by tests/farm/run.sh for one run; removed with its folder.
ClusterName=mortarfarm
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/munge.socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
MailProg=/bin/true
ReturnToService=2
KillWait=5
StateSaveLocation=$work/slurm/state
SlurmdSpoolDir=$work/slurm/spool
SlurmctldPidFile=${pid_file[slurmctld]}
SlurmdPidFile=${pid_file[slurmd]}
SlurmctldLogFile=$work/slurm/slurmctld.log
SlurmdLogFile=$work/slurm/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
$node_line NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=farm Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
say "cluster on 127.0.0.1, slurmctld port $ctld_port, slurmd port $slurmd_port, in $work"
slurmctld -D -c -f "$conf" > "$work/slurm/slurmctld.out" 2>&1 &
started[slurmctld]=$!
wait_for 30 "answer from slurmctld" scontrol ping
slurmd -D -N "$host" -f "$conf" > "$work/slurm/slurmd.out" 2>&1 &
started[slurmd]=$!
node_idle() { [ "$(sinfo -h -n "$host" -o %t)" = "idle" ]; }
wait_for 60 "idle node $host" node_idle
# Both daemons listen on 127.0.0.1 alone (NoCtldInAddrAny, NoInAddrAny): on no other address.
for port in "$ctld_port" "$slurmd_port"; do
    listeners="$(awk -v p="$(printf '%04X' "$port")" '$4 == "0A" && toupper($2) ~ (":" p "$") {print $2}' \
        /proc/net/tcp /proc/net/tcp6)"
    [ "$listeners" = "0100007F:$(printf '%04X' "$port")" ] ||
        fail "port $port is not listened on 127.0.0.1 alone: ${listeners:-nothing} (/proc/net/tcp)"
done
say "cluster up in $((SECONDS - t0)) s"

# ---- The README's recipe, as written: the job script, the sbatch line and the oiiotool line.
readme="$root/README.md"
awk '/^```sh$/ {on = 1; first = 1; next}
     /^```$/ {if (take) exit; on = 0; next}
     on && first {first = 0; take = ($0 == "#!/bin/bash")}
     take' "$readme" > "$work/job/crop.sh"
grep -q '^#SBATCH --array=' "$work/job/crop.sh" || fail "found no #!/bin/bash block with #SBATCH --array in README.md"
# The block after it: the submission and, once the array is done, the assembly.
submit_line="$(grep -m1 -E '^sbatch ' "$readme" | sed -E 's/[[:space:]]+#.*$//')"
assemble_line="$(grep -m1 -E '^oiiotool .*part_' "$readme" | sed -E 's/[[:space:]]+#.*$//')"
[ "$submit_line" = "sbatch crop.sh" ] || fail "README.md's submission is '$submit_line', not 'sbatch crop.sh'"
[ -n "$assemble_line" ] || fail "found no oiiotool line assembling part_*.exr in README.md"
frame="$(sed -nE 's/.* -o +([^ ]+\.exr)$/\1/p' <<< "$assemble_line")"
[ -n "$frame" ] || fail "the README's assembly writes no .exr (-o FILE last): $assemble_line"
# The single-machine render: the script's slrender line without its crop, to one file.
render_line="$(grep -m1 -E '^build/bin/slrender ' "$work/job/crop.sh")" ||
    fail "the README's job script runs no build/bin/slrender"
single_line="$(sed -E 's/ --crop( +[^ ]+){4}//; s/ -o +[^ ]+/ -o single.exr/' <<< "$render_line")"
[[ "$single_line" != *'$'* && "$single_line" == *" -o single.exr"* ]] ||
    fail "could not make a full-frame render from the job script's line: $render_line"

# The job runs where it was submitted, as from the top of a build: build/bin/slrender is the one under test.
ln -s "$slrender" "$work/job/build/bin/slrender"
cd "$work/job"
say "job script from README.md:"
sed 's/^/    /' crop.sh
out="$(sbatch crop.sh 2>&1)" || fail "sbatch crop.sh: $out"
[[ "$out" =~ ^Submitted\ batch\ job\ ([0-9]+)$ ]] || fail "sbatch crop.sh said: $out"
job_id="${BASH_REMATCH[1]}"
say "submitted job array $job_id"
t0=$SECONDS
array_done() { [ -z "$(squeue -h -j "$job_id")" ]; }
wait_for 300 "end of job array $job_id" array_done

# Every task of the array ran to completion with status 0.
tasks="$(scontrol -o show job "$job_id")" || fail "scontrol show job $job_id: $tasks"
expected="$(sed -nE 's/^#SBATCH --array=0-([0-9]+)$/\1/p' crop.sh)"
[ -n "$expected" ] || fail "the job script's array is not 0-N: $(grep '^#SBATCH --array' crop.sh)"
count=0
while read -r line; do
    state="$(grep -oE 'JobState=[A-Z_]+' <<< "$line")"
    code="$(grep -oE ' ExitCode=[0-9:]+' <<< "$line")"
    task="$(grep -oE 'ArrayTaskId=[0-9]+' <<< "$line")"
    [ "$state" = "JobState=COMPLETED" ] && [ "$code" = " ExitCode=0:0" ] ||
        fail "task $task of job $job_id ended $state$code"
    count=$((count + 1))
done <<< "$tasks"
((count == expected + 1)) || fail "job $job_id ran $count tasks, the script asks for $((expected + 1))"
say "$count tasks completed in $((SECONDS - t0)) s"
job_id=""

eval "$assemble_line" || fail "the README's assembly failed: $assemble_line"
eval "$single_line" || fail "the single-machine render failed: $single_line"
same() { idiff -fail 0 -failpercent 0 -warn 0 -warnpercent 0 "$1" "$2"; }
same single.exr "$frame" > idiff.txt 2>&1 ||
    fail "the assembled $frame differs from the single-machine render: $(cat idiff.txt)"
# The comparison can tell: a frame with part_0 left out is not the render.
partial=(part_1.exr)
for ((i = 2; i < count; i++)); do partial+=("part_$i.exr" --add); done
oiiotool "${partial[@]}" -o partial.exr
! same single.exr partial.exr > /dev/null 2>&1 || fail "idiff does not tell a frame with part_0 missing from the render"
say "PASSED in $SECONDS s: $frame, assembled from the $count tasks of a Slurm job array, equals the single-machine render bit for bit"
