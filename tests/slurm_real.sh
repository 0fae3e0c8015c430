#!/usr/bin/env bash
# make test-slurm: tools/slurm/render-array.sh against a real one-node Slurm.
# Usage: bash tests/slurm_real.sh BUILD_DIR   (BUILD_DIR/irid must exist)
#
#  1. installs Debian's slurm-wlm and munge when missing (as root, the way
#     tools/install-deps.sh installs packages; the packages' own services are
#     not started);
#  2. starts, in a temporary folder and by pid, its own munged (own key and
#     socket), slurmctld and slurmd (a generated slurm.conf: this host as the
#     one node with the CPUs and memory `slurmd -C` reports, no cgroups, no
#     accounting, free ports), and waits until sinfo shows the node idle;
#  3. renders the plates scene as an 8-task array (render-array.sh), waits for
#     the merge job and checks that the merged EXR is the one-shot render's,
#     byte for byte;
#  4. cancels one task of a held array: the merge job fails naming the missing
#     tile; rerunning that task alone and merging again (the commands the
#     merge printed) gives the same bytes;
#  5. shows why the merge waits with afterany, not afterok: after a failed job
#     an afterok job stays pending (DependencyNeverSatisfied), naming nothing.
# Every daemon it started (and any job step left) is stopped by pid on exit,
# success or failure, and checked to be gone.  Any mismatch, timeout or daemon
# that does not start exits non-zero with the reason (and the daemon's log).
set -uo pipefail

src=$(cd "$(dirname "$0")/.." && pwd)
if [ $# -ne 1 ] || [ ! -x "$1/irid" ]; then
    echo "usage: bash tests/slurm_real.sh BUILD_DIR   (BUILD_DIR/irid must exist: make build)" >&2
    exit 2
fi
build=$(cd "$1" && pwd)
irid=$build/irid
# the build's kernel cache, as ctest uses it (tests/CMakeLists.txt); the jobs inherit it
export IRID_CACHE_DIR=${IRID_CACHE_DIR:-$build/kernel-cache}
scene=$src/scenes/plates-uniform.json
opts=(--width 96 --height 54 --spp 4)
ntiles=8
t0=$(date +%s)

say() { echo "test-slurm: $*"; }
fail() { echo "test-slurm: FAIL: $*" >&2; exit 1; }

# -- 1. packages ------------------------------------------------------------
packages=(slurm-wlm munge)
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    if [ "$(id -u)" -ne 0 ]; then
        echo "test-slurm: missing packages: ${missing[*]}; run as root:" >&2
        echo "test-slurm:   sudo apt-get update && sudo apt-get install -y --no-install-recommends ${missing[*]}" >&2
        exit 1
    fi
    say "installing ${missing[*]}"
    # The packages' services (a system munged, slurmctld, slurmd) must not
    # start: this test starts its own daemons and leaves none running.  A
    # policy-rc.d that denies every start does that for invoke-rc.d and
    # deb-systemd-invoke; one already there (e.g. in a container) is kept.
    own_policy=0
    if [ ! -e /usr/sbin/policy-rc.d ]; then
        trap 'rm -f /usr/sbin/policy-rc.d' EXIT # also when apt-get is interrupted
        printf '#!/bin/sh\n# tests/slurm_real.sh: no service starts while it installs slurm-wlm and munge\nexit 101\n' \
            > /usr/sbin/policy-rc.d
        chmod 755 /usr/sbin/policy-rc.d
        own_policy=1
    fi
    export DEBIAN_FRONTEND=noninteractive
    rc=0
    { apt-get update -qq && apt-get install -y -qq --no-install-recommends "${missing[@]}"; } || rc=$?
    [ $own_policy -eq 0 ] || { rm -f /usr/sbin/policy-rc.d; trap - EXIT; }
    [ $rc -eq 0 ] || fail "apt-get install ${missing[*]} exited $rc"
fi
for b in munged slurmctld slurmd sinfo sbatch squeue scontrol scancel; do
    command -v "$b" > /dev/null || fail "$b not found after installing ${packages[*]}"
done
mungekey_bin=$(command -v mungekey || true)
[ "$(id -u)" -eq 0 ] || fail "slurmd must run as root to start jobs (run as root, or sudo make test-slurm)"

# -- 2. a one-node cluster in a temporary folder ----------------------------
t=$(mktemp -d /tmp/irid-slurm.XXXXXX)
pids=()        # daemons started here, in start order
ok=0
# steps: the processes of this cluster's jobs (slurmstepd detaches from slurmd
# and its environment is overwritten by its title): those working in $t, where
# the jobs are submitted, or carrying its SLURM_CONF; not the daemons nor
# their children
steps() {
    for d in /proc/[0-9]*; do
        p=${d#/proc/}
        [ "$p" != $$ ] || continue
        case " ${pids[*]} " in *" $p "*) continue ;; esac
        # a daemon's own helper (slurmctld's slurmscriptd) ends with it
        pp=$(awk '/^PPid:/ { print $2 }' "$d/status" 2> /dev/null)
        case " ${pids[*]} " in *" $pp "*) continue ;; esac
        c=$(readlink "$d/cwd" 2> /dev/null) || continue
        case $c/ in
            "$t"/*) echo "$p"; continue ;;
        esac
        if tr '\0' '\n' 2> /dev/null < "$d/environ" | grep -qxF "SLURM_CONF=$t/slurm.conf"; then echo "$p"; fi
    done
}
# stop PID...: SIGTERM, then SIGKILL after 10 s
stop() {
    for p in "$@"; do
        kill -TERM "$p" 2> /dev/null || continue
        for _ in $(seq 50); do kill -0 "$p" 2> /dev/null || break; sleep 0.2; done
        if kill -0 "$p" 2> /dev/null; then
            echo "test-slurm: pid $p ($(cat "/proc/$p/comm" 2> /dev/null)) ignored SIGTERM for 10 s: SIGKILL" >&2
            kill -KILL "$p" 2> /dev/null
        fi
        wait "$p" 2> /dev/null
    done
}
cleanup() {
    rc=$?
    trap - EXIT
    cd / || true
    # cancel every job and give the steps time to end while slurmd still runs
    if [ ${#pids[@]} -ge 3 ]; then
        scancel --quiet --full "--user=$(id -un)" > /dev/null 2>&1 || true
        for _ in $(seq 75); do
            [ -z "$(squeue -h 2> /dev/null)" ] && [ -z "$(steps)" ] && break
            sleep 0.2
        done
    fi
    left=$(steps)
    if [ -n "$left" ]; then
        echo "test-slurm: job processes still running after scancel: ${left//$'\n'/ }: stopping them" >&2
        # shellcheck disable=SC2086
        stop $left
    fi
    # slurmd, then slurmctld, then munged (the reverse start order)
    for ((k = ${#pids[@]} - 1; k >= 0; k--)); do stop "${pids[k]}"; done
    still=""
    for p in "${pids[@]}" $(steps); do
        if kill -0 "$p" 2> /dev/null; then still="$still $p($(cat "/proc/$p/comm" 2> /dev/null))"; fi
    done
    if [ -n "$still" ]; then
        echo "test-slurm: FAIL: still running after the clean-up:$still" >&2
        rc=1
    elif [ ${#pids[@]} -gt 0 ]; then
        echo "test-slurm: stopped every daemon it started (pids ${pids[*]}); no job process is left"
    fi
    if [ $rc -eq 0 ] && [ $ok -eq 1 ]; then
        rm -rf "$t"
        echo "test-slurm: passed in $(($(date +%s) - t0)) s"
    else
        [ $rc -ne 0 ] || rc=1
        echo "test-slurm: FAILED; the cluster's files and logs are kept in $t" >&2
    fi
    exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# log_tail NAME FILE...: the end of a daemon's logs, for a failure message
log_tail() {
    n=$1; shift
    for f in "$@"; do
        echo "--- $n: $f (last 30 lines)" >&2
        if [ -e "$f" ]; then tail -n 30 "$f" | awk '{ print "  | " $0 }' >&2; else echo "  (no such file)" >&2; fi
    done
}
# alive PID NAME FILES...: fails with the daemon's logs when it has exited
alive() {
    p=$1 n=$2; shift 2
    if ! kill -0 "$p" 2> /dev/null; then
        wait "$p" 2> /dev/null; r=$?
        log_tail "$n" "$@"
        fail "$n (pid $p) exited with status $r at start-up; its log is above"
    fi
}
# a TCP port nothing listens on (state 0A in /proc/net/tcp*), from 20000 up
used_ports=$(awk '$4 == "0A" { split($2, a, ":"); print strtonum("0x" a[2]) }' /proc/net/tcp /proc/net/tcp6 2>/dev/null)
free_port() {
    p=$1
    while printf '%s\n' "$used_ports" | grep -qx "$p"; do p=$((p + 1)); done
    echo "$p"
}
ctld_port=$(free_port $((20000 + $$ % 20000)))
slurmd_port=$(free_port $((ctld_port + 1)))

# munge: its own key and socket (a system munged, if any, is not used)
mkdir -m 700 "$t/munge"
if [ -n "$mungekey_bin" ]; then
    "$mungekey_bin" --create --keyfile="$t/munge/munge.key" || fail "mungekey could not create a key"
else
    dd if=/dev/urandom of="$t/munge/munge.key" bs=1024 count=1 status=none
fi
chmod 400 "$t/munge/munge.key"
sock=$t/munge/munge.socket
munged --foreground --force --socket="$sock" --key-file="$t/munge/munge.key" \
    --pid-file="$t/munge/munged.pid" --log-file="$t/munge/munged.log" --seed-file="$t/munge/munged.seed" \
    > "$t/munge/stdout.log" 2>&1 &
pids+=($!)
munged_pid=$!
for _ in $(seq 50); do
    [ -S "$sock" ] && munge -n -S "$sock" 2>/dev/null | unmunge -S "$sock" > /dev/null 2>&1 && break
    alive $munged_pid munged "$t/munge/munged.log" "$t/munge/stdout.log"
    sleep 0.2
done
munge -n -S "$sock" 2>/dev/null | unmunge -S "$sock" > /dev/null 2>&1 ||
    { log_tail munged "$t/munge/munged.log" "$t/munge/stdout.log"; fail "munged (pid $munged_pid) does not answer on $sock"; }
say "munged up (pid $munged_pid, socket $sock)"

# the node as slurmd sees it: "NodeName=host CPUs=2 Boards=1 ... RealMemory=24105"
node_hw=$(slurmd -C 2>&1 | head -n 1)
case $node_hw in
    NodeName=*CPUs=*RealMemory=*) ;;
    *) fail "slurmd -C did not describe this node: $node_hw" ;;
esac
node_hw=${node_hw#NodeName=* }
host=$(hostname -s)
mkdir -p "$t/state" "$t/spool"
: > "$t/plugstack.conf"
cat > "$t/slurm.conf" <<EOF
# generated by tests/slurm_real.sh: one node on this host, no cgroups, no accounting
ClusterName=iridtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
StateSaveLocation=$t/state
SlurmdSpoolDir=$t/spool
SlurmctldPidFile=$t/slurmctld.pid
SlurmdPidFile=$t/slurmd.pid
SlurmctldLogFile=$t/slurmctld.log
SlurmdLogFile=$t/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
PlugStackConfig=$t/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
MpiDefault=none
MailProg=/bin/true
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
# finished jobs stay visible to scontrol for 10 minutes (there is no accounting)
MinJobAge=600
KillWait=5
NodeName=irid0 NodeHostname=$host NodeAddr=127.0.0.1 $node_hw State=UNKNOWN
PartitionName=irid Nodes=irid0 Default=YES MaxTime=INFINITE State=UP
EOF
# only this cluster's settings: none inherited (e.g. from a job of another Slurm)
for v in $(compgen -e | grep -E '^(SLURM|SBATCH|SALLOC|SRUN|SQUEUE|SINFO|SCONTROL)_'); do unset "$v"; done
export SLURM_CONF=$t/slurm.conf
# slurmctld -i: no saved state to recover (a fresh folder)
slurmctld -D -i -f "$SLURM_CONF" > "$t/slurmctld.stdout" 2>&1 &
pids+=($!)
ctld_pid=$!
for _ in $(seq 100); do
    scontrol ping 2>/dev/null | grep -q "is UP" && break
    alive $ctld_pid slurmctld "$t/slurmctld.log" "$t/slurmctld.stdout"
    sleep 0.3
done
scontrol ping 2>/dev/null | grep -q "is UP" ||
    { log_tail slurmctld "$t/slurmctld.log" "$t/slurmctld.stdout"; fail "slurmctld (pid $ctld_pid) does not answer scontrol ping after 30 s"; }
say "slurmctld up (pid $ctld_pid, port $ctld_port)"
slurmd -D -N irid0 -f "$SLURM_CONF" > "$t/slurmd.stdout" 2>&1 &
pids+=($!)
slurmd_pid=$!
state=
for _ in $(seq 100); do
    state=$(sinfo -h -N -n irid0 -o '%t' 2>/dev/null)
    [ "$state" = idle ] && break
    alive $slurmd_pid slurmd "$t/slurmd.log" "$t/slurmd.stdout"
    sleep 0.3
done
if [ "$state" != idle ]; then
    log_tail slurmd "$t/slurmd.log" "$t/slurmd.stdout"
    log_tail slurmctld "$t/slurmctld.log"
    fail "the node irid0 is '${state:-unknown}', not idle, 30 s after slurmd started (pid $slurmd_pid); the logs are above"
fi
say "slurmd up (pid $slurmd_pid, port $slurmd_port); sinfo: node irid0 idle ($node_hw)"

# job_state ID: JobState of a job (of an array: of each task, one per line)
job_state() { scontrol -o show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p'; }
job_field() { scontrol -o show job "$1" 2>/dev/null | sed -n "s/.* $2=\([^ ]*\).*/\1/p" | head -n 1; }
# wait_done ID SECONDS: waits until the job has ended (COMPLETED, FAILED, ...)
wait_done() {
    id=$1 deadline=$(($(date +%s) + $2))
    while :; do
        s=$(job_state "$id")
        case $s in
            COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY|BOOT_FAIL|DEADLINE|PREEMPTED) return 0 ;;
            "") fail "job $id is unknown to scontrol (slurmctld log: $t/slurmctld.log)" ;;
        esac
        if [ "$(date +%s)" -ge "$deadline" ]; then
            scontrol -o show job "$id" >&2
            log_tail slurmctld "$t/slurmctld.log"
            fail "job $id is still $s after $2 s"
        fi
        sleep 0.5
    done
}
# submitted OUTPUT: the two job ids render-array.sh printed
ids_of() {
    array_id=$(printf '%s\n' "$1" | sed -n 's/^render array: \([0-9]*\) .*/\1/p')
    merge_id=$(printf '%s\n' "$1" | sed -n 's/^merge: \([0-9]*\) .*/\1/p')
    [ -n "$array_id" ] && [ -n "$merge_id" ] || fail "render-array.sh printed no job ids: $1"
}

# -- 3. the plates as an 8-task array -----------------------------------------
cd "$t" || fail "cannot enter $t"
"$irid" render "$scene" -o "$t/full.exr" "${opts[@]}" > "$t/full.log" 2>&1 ||
    { cat "$t/full.log" >&2; fail "the one-shot render failed"; }
sub=$(IRID=$irid sh "$src/tools/slurm/render-array.sh" "$scene" "$t/array.exr" $ntiles "${opts[@]}" 2>&1) ||
    fail "render-array.sh failed: $sub"
echo "$sub"
ids_of "$sub"
wait_done "$merge_id" 300
[ "$(job_state "$merge_id")" = COMPLETED ] ||
    { cat "$t/array.pieces/merge.log" >&2; fail "the merge job $merge_id ended $(job_state "$merge_id"), not COMPLETED (its log is above)"; }
states=$(job_state "$array_id" | sort | uniq -c | awk '{ printf "%s%s %s", s, $1, $2; s = ", " }')
[ "$states" = "$ntiles COMPLETED" ] || fail "the array $array_id's tasks ended: $states (not $ntiles COMPLETED)"
nodes=$(job_field "${array_id}_0" NodeList)
[ "$nodes" = irid0 ] || fail "task 0 ran on '$nodes', not irid0"
cmp "$t/array.exr" "$t/full.exr" || fail "the merged array ($t/array.exr) differs from the one-shot render"
say "the $ntiles tasks of array $array_id and merge job $merge_id COMPLETED on irid0; the merged EXR is the one-shot render's bytes"

# -- 4. a cancelled task: the merge fails naming it; its rerun merges to the same bytes
sub=$(IRID=$irid SBATCH_OPTS=--hold sh "$src/tools/slurm/render-array.sh" "$scene" "$t/held.exr" $ntiles "${opts[@]}" 2>&1) ||
    fail "render-array.sh (held) failed: $sub"
echo "$sub"
ids_of "$sub"
scancel "${array_id}_3" || fail "scancel ${array_id}_3 failed"
scontrol release "$array_id" && scontrol release "$merge_id" || fail "scontrol release failed"
wait_done "$merge_id" 300
# a pending task that is cancelled leaves the array (scontrol no longer knows it)
tasks=$(scontrol -o show job "$array_id" 2>/dev/null | sed -n 's/.* ArrayTaskId=\([0-9]*\) .*JobState=\([A-Z_]*\).*/\1 \2/p' | sort -n | tr '\n' ' ')
[ "$tasks" = "0 COMPLETED 1 COMPLETED 2 COMPLETED 4 COMPLETED 5 COMPLETED 6 COMPLETED 7 COMPLETED " ] ||
    fail "with task 3 cancelled the array $array_id's tasks are: $tasks"
s=$(job_state "$merge_id")
log=$t/held.pieces/merge.log
[ "$s" = FAILED ] || { cat "$log" >&2; fail "with task 3 cancelled the merge job $merge_id ended $s, not FAILED"; }
[ ! -e "$t/held.exr" ] || fail "the failed merge wrote $t/held.exr"
grep -q "tile 3/$ntiles is missing: $t/held.pieces/piece-3.exr" "$log" ||
    { cat "$log" >&2; fail "the failed merge's log does not name tile 3/$ntiles (it is above)"; }
[ "$(grep -c "is missing" "$log")" = 1 ] || { cat "$log" >&2; fail "the failed merge names other tiles than 3"; }
say "task ${array_id}_3 cancelled: merge job $merge_id FAILED, saying:"
sed 's/^/    /' "$log"
# rerun task 3 alone and merge again, with the commands the merge printed
rerun=$(grep -m 1 '^  sbatch --array=3 ' "$log" | sed 's/^  sbatch /sbatch --parsable /')
remerge=$(grep -m 1 '^  sbatch --job-name=irid-merge ' "$log")
[ -n "$rerun" ] && [ -n "$remerge" ] || fail "the failed merge's log gives no commands to rerun the task and merge"
r_id=$(eval "$rerun") || fail "resubmitting task 3 failed: $rerun"
r_id=${r_id%%;*}
m_id=$(eval "${remerge/#  sbatch /sbatch --parsable --dependency=afterok:$r_id }") || fail "resubmitting the merge failed: $remerge"
m_id=${m_id%%;*}
wait_done "$m_id" 300
[ "$(job_state "$r_id")" = COMPLETED ] || fail "the rerun of task 3 (job $r_id) ended $(job_state "$r_id")"
[ "$(job_state "$m_id")" = COMPLETED ] || { cat "$log" >&2; fail "the second merge (job $m_id) ended $(job_state "$m_id")"; }
cmp "$t/held.exr" "$t/full.exr" || fail "after rerunning task 3 the merged EXR ($t/held.exr) differs from the one-shot render"
say "task 3 rerun alone (job $r_id) and merged again (job $m_id): the one-shot render's bytes"

# -- 5. why afterany: an afterok job after a failed one is never run ----------
f_id=$(sbatch --parsable --job-name=irid-fails --output=/dev/null --wrap=false) || fail "sbatch of a failing job failed"
f_id=${f_id%%;*}
d_id=$(sbatch --parsable --job-name=irid-afterok --output=/dev/null --dependency=afterok:"$f_id" --wrap=true) ||
    fail "sbatch of an afterok job failed"
d_id=${d_id%%;*}
wait_done "$f_id" 60
reason=
for _ in $(seq 60); do
    reason=$(job_field "$d_id" Reason)
    [ "$reason" = DependencyNeverSatisfied ] && break
    sleep 0.5
done
[ "$(job_state "$f_id")" = FAILED ] || fail "job $f_id (false) ended $(job_state "$f_id"), not FAILED"
[ "$(job_state "$d_id")" = PENDING ] && [ "$reason" = DependencyNeverSatisfied ] ||
    fail "the afterok job $d_id after a failed job is $(job_state "$d_id") ($reason), not PENDING (DependencyNeverSatisfied): render-array.sh's comment on afterok is wrong"
scancel "$d_id"
say "an afterok job after a failed one stays PENDING (DependencyNeverSatisfied): the merge uses afterany"

ok=1
