#!/usr/bin/env bash
# End-to-end test of the SLURM scripts on a real one-node cluster on localhost:
#   1. install slurm-wlm + munge (Debian; skipped when they are there), write
#      /etc/slurm/slurm.conf, start munged, slurmctld and slurmd by hand (no systemd);
#   2. submit the LED scene as a 4-shard array plus a dependent merge + report job
#      (scripts/slurm/submit.sh) and poll `scontrol show job` until they finish;
#   3. trace the same run in one process and check the merged tally is the same, bit for bit
#      (tally digests), and complete.
# The daemons are stopped by pid on exit, also on failure; daemons left by an earlier run are
# stopped first. Needs root. Prints PASS/FAIL lines; exit 0 only if every check passed.
#
#   bash tests/slurm/run_test.sh                  (what .ci/run does)
# Environment: PHOTONS (default 20000), SHARDS (4), FLUORAY (a built binary; default: cargo
# build --release, then target/release/fluoray), KEEP=1 keeps the work directory,
# FLUORAY_SKIP_SLURM=1 skips the test (exit 0).
# See docs/architecture.md, "Testing on a one-node Slurm cluster", for the setup this follows.
set -euo pipefail

REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
PHOTONS=${PHOTONS:-20000}
SHARDS=${SHARDS:-4}
CONFIG="$REPO/configs/led_white.toml"
NAME=led_white
CONF=/etc/slurm/slurm.conf
MARK="# written by fluoray tests/slurm/run_test.sh"
STATE=/run/fluoray-slurm-test # our record of the daemons' pids
T0=$(date +%s.%N)

say() { echo "slurm-test: $*"; }
pass() { echo "PASS: $*"; }
FAILED=0
fail() {
    echo "FAIL: $*"
    FAILED=1
}
die() {
    echo "FAIL: $*"
    exit 1
}
since() { awk -v a="$1" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }'; }

if [ "${FLUORAY_SKIP_SLURM:-0}" = 1 ]; then
    echo "SKIP: SLURM test (FLUORAY_SKIP_SLURM=1)"
    exit 0
fi
[ "$(id -u)" = 0 ] || die "the SLURM test needs root (it installs packages and starts daemons); run it as root or set FLUORAY_SKIP_SLURM=1"

# ---------------------------------------------------------------- stopping daemons by pid
# pid_alive PID NAME: PID runs a process called NAME (guards against reused pids)
pid_alive() {
    [ -n "$1" ] && [ -r "/proc/$1/comm" ] && [ "$(cat "/proc/$1/comm" 2>/dev/null)" = "$2" ]
}
# stop_pid PID NAME: SIGTERM, wait up to 10 s, then SIGKILL
stop_pid() {
    local pid=$1 name=$2
    pid_alive "$pid" "$name" || return 0
    kill -TERM "$pid" 2>/dev/null || return 0
    for _ in $(seq 1 100); do
        pid_alive "$pid" "$name" || { say "stopped $name (pid $pid)"; return 0; }
        sleep 0.1
    done
    say "$name (pid $pid) ignored SIGTERM; SIGKILL"
    kill -KILL "$pid" 2>/dev/null || true
}
# stop_daemons: slurmd, slurmctld, munged, by their pid files and ours
stop_daemons() {
    local name file pid
    for name in slurmd slurmctld munged; do
        case $name in
        slurmd) file=/run/slurm/slurmd.pid ;;
        slurmctld) file=/run/slurm/slurmctld.pid ;;
        munged) file=/run/munge/munged.pid ;;
        esac
        for pid in "$(cat "$STATE/$name.pid" 2>/dev/null || true)" "$(cat "$file" 2>/dev/null || true)"; do
            stop_pid "$pid" "$name"
        done
        rm -f "$STATE/$name.pid"
    done
}

JOBS=()
WORK=
cleanup() {
    local rc=$?
    set +e
    if [ ${#JOBS[@]} -gt 0 ] && command -v scancel >/dev/null; then
        scancel "${JOBS[@]}" 2>/dev/null
        # let cancelled tasks end before their slurmd goes
        for _ in $(seq 1 50); do
            [ -z "$(squeue -h -j "$(IFS=,; echo "${JOBS[*]}")" 2>/dev/null)" ] && break
            sleep 0.2
        done
    fi
    stop_daemons
    if [ "$rc" -ne 0 ] || [ "$FAILED" -ne 0 ]; then
        [ -n "$WORK" ] && say "work directory kept: $WORK"
        echo "FAIL: SLURM test (exit $rc)"
        [ "$rc" -ne 0 ] || rc=1
    else
        if [ -n "$WORK" ] && [ "${KEEP:-0}" != 1 ]; then rm -rf "$WORK"; fi
        echo "PASS: SLURM test in $(since "$T0") s"
    fi
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# ---------------------------------------------------------------- 1. install
t=$(date +%s.%N)
need_install=0
for b in sbatch scontrol squeue sinfo scancel slurmctld slurmd munged munge unmunge; do
    command -v "$b" >/dev/null || PATH=$PATH:/usr/sbin:/sbin
    command -v "$b" >/dev/null || need_install=1
done
if [ $need_install = 1 ]; then
    say "installing slurm-wlm and munge (apt-get)"
    export DEBIAN_FRONTEND=noninteractive
    APTLOG=$(mktemp /tmp/fluoray-slurm-apt.XXXXXX)
    # registries can hiccup: three tries, a pause between them
    installed=0
    for try in 1 2 3; do
        if apt-get update -q </dev/null >>"$APTLOG" 2>&1 &&
            apt-get install -y -q -o DPkg::Lock::Timeout=120 slurm-wlm munge </dev/null >>"$APTLOG" 2>&1; then
            installed=1
            break
        fi
        say "apt-get try $try failed; retrying"
        sleep $((try * 5))
    done
    [ $installed = 1 ] || { tail -n 20 "$APTLOG"; die "apt-get install slurm-wlm munge failed three times"; }
    rm -f "$APTLOG"
    pass "installed slurm-wlm and munge in $(since "$t") s"
else
    say "slurm-wlm and munge already installed"
fi
INSTALL_S=$(since "$t")

# ---------------------------------------------------------------- 2. configure and start
t=$(date +%s.%N)
mkdir -p "$STATE"
stop_daemons # left by an earlier run, if any

if [ ! -s /etc/munge/munge.key ]; then
    say "creating /etc/munge/munge.key"
    mkdir -p /etc/munge
    if command -v mungekey >/dev/null; then
        mungekey --create --keyfile=/etc/munge/munge.key
    else
        dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
    fi
fi
chown munge:munge /etc/munge/munge.key
chmod 400 /etc/munge/munge.key

if [ -f "$CONF" ] && ! grep -qxF "$MARK" "$CONF"; then
    die "$CONF exists and was not written by this test; not overwriting it (move it away to run the test)"
fi
CPUS=$(nproc)
# the scripts ask for --mem: the node must offer memory (90 % of this machine's, MB)
MEM_MB=$(awk '/^MemTotal:/ { print int($2 / 1024 * 0.9) }' /proc/meminfo)
mkdir -p /etc/slurm
cat >"$CONF" <<EOC
$MARK
# A one-node cluster on localhost (see docs/architecture.md, "Testing on a one-node Slurm cluster").
ClusterName=localcluster
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurm/slurmctld.pid
SlurmdPidFile=/run/slurm/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
SlurmctldPort=6817
SlurmdPort=6818
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=$MEM_MB State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
SchedulerParameters=bf_interval=1,sched_min_interval=100000
EOC

# wait_pidfile FILE NAME: until FILE names a live NAME (10 s), then record it in $STATE
wait_pidfile() {
    local file=$1 name=$2 pid
    for _ in $(seq 1 100); do
        pid=$(cat "$file" 2>/dev/null || true)
        if pid_alive "$pid" "$name"; then
            echo "$pid" >"$STATE/$name.pid"
            say "$name running (pid $pid)"
            return 0
        fi
        sleep 0.1
    done
    return 1
}

mkdir -p /run/munge /var/log/munge /var/lib/munge
chown munge:munge /run/munge /var/log/munge /var/lib/munge
chmod 755 /run/munge
rm -f /run/munge/munged.pid
runuser -u munge -- /usr/sbin/munged </dev/null || die "munged did not start (see /var/log/munge/munged.log)"
wait_pidfile /run/munge/munged.pid munged || die "munged wrote no pid file"
munge -n </dev/null | unmunge >/dev/null || die "munge -n | unmunge failed"
pass "munge works"

mkdir -p /var/spool/slurmctld /var/spool/slurmd /run/slurm /var/log/slurm
rm -f /run/slurm/slurmctld.pid /run/slurm/slurmd.pid
# -c: forget jobs and node states saved by an earlier run
/usr/sbin/slurmctld -c </dev/null || die "slurmctld did not start (see /var/log/slurm/slurmctld.log)"
wait_pidfile /run/slurm/slurmctld.pid slurmctld || die "slurmctld wrote no pid file (see /var/log/slurm/slurmctld.log)"
/usr/sbin/slurmd -N localhost </dev/null || die "slurmd did not start (see /var/log/slurm/slurmd.log)"
wait_pidfile /run/slurm/slurmd.pid slurmd || die "slurmd wrote no pid file (see /var/log/slurm/slurmd.log)"

state=
for _ in $(seq 1 60); do
    state=$(sinfo -h -N -n localhost -o %t 2>/dev/null | head -n1 || true)
    [ "$state" = idle ] && break
    case $state in down* | drain* | drng*)
        scontrol update NodeName=localhost State=RESUME 2>/dev/null || true ;;
    esac
    sleep 0.5
done
if [ "$state" != idle ]; then
    tail -n 20 /var/log/slurm/slurmctld.log /var/log/slurm/slurmd.log 2>/dev/null || true
    die "node localhost not idle after 30 s (sinfo: '${state}')"
fi
DAEMONS_S=$(since "$t")
pass "one-node cluster up (localhost, $CPUS CPUs, idle) in $DAEMONS_S s"

# ---------------------------------------------------------------- 3. the binary
t=$(date +%s.%N)
if [ -z "${FLUORAY:-}" ]; then
    if command -v cargo >/dev/null; then
        (cd "$REPO" && cargo build --release --quiet) || die "cargo build --release failed"
    fi
    FLUORAY="$REPO/target/release/fluoray"
fi
[ -x "$FLUORAY" ] || die "no fluoray binary at $FLUORAY (build with cargo build --release or set FLUORAY)"
FLUORAY=$(realpath "$FLUORAY")
export FLUORAY
say "binary $FLUORAY ($(since "$t") s)"

# ---------------------------------------------------------------- 4. array + merge
WORK=$(mktemp -d /tmp/fluoray-slurm-test.XXXXXX)
chmod 755 "$WORK"
OUT="$WORK/sharded"
t=$(date +%s.%N)
(cd "$WORK" && "$REPO/scripts/slurm/submit.sh" "$CONFIG" "$PHOTONS" "$OUT" "$SHARDS") >"$WORK/submit.out" ||
    die "submit.sh failed: $(cat "$WORK/submit.out")"
ARRAY_JOB=$(sed -n 's/^ARRAY_JOB=//p' "$WORK/submit.out")
MERGE_JOB=$(sed -n 's/^MERGE_JOB=//p' "$WORK/submit.out")
if [ -z "$ARRAY_JOB" ] || [ -z "$MERGE_JOB" ]; then
    die "submit.sh printed no job ids: $(cat "$WORK/submit.out")"
fi
JOBS=("$ARRAY_JOB" "$MERGE_JOB")
pass "submitted array job $ARRAY_JOB ($SHARDS shards) and merge job $MERGE_JOB (afterok:$ARRAY_JOB)"

show_logs() {
    local f
    for f in "$OUT"/logs/*; do
        [ -f "$f" ] || continue
        echo "---- $f"
        tail -n 20 "$f"
    done
    echo "---- scontrol show job"
    scontrol show job "$ARRAY_JOB" 2>&1 | grep -E 'JobId=|JobState=|ExitCode=' || true
    scontrol show job "$MERGE_JOB" 2>&1 | grep -E 'JobId=|JobState=|ExitCode=' || true
    echo "---- slurmctld.log"
    tail -n 15 /var/log/slurm/slurmctld.log 2>/dev/null || true
}

# wait_job ID WANT TIMEOUT: poll `scontrol -o show job ID` (one line per array task) until
# WANT records say JobState=COMPLETED with ExitCode=0:0; fail at once on a final bad state
wait_job() {
    local id=$1 want=$2 timeout=$3 start lines ok bad
    start=$(date +%s)
    while :; do
        lines=$(scontrol -o show job "$id" 2>&1) || {
            echo "$lines"
            return 1
        }
        ok=$(grep -c 'JobState=COMPLETED .*ExitCode=0:0' <<<"$lines" || true)
        bad=$(grep -oE 'JobState=(FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY|BOOT_FAIL|DEADLINE|PREEMPTED)|JobState=COMPLETED .*ExitCode=[1-9][0-9]*:[0-9]+|Reason=DependencyNeverSatisfied' <<<"$lines" | sort | uniq -c | awk '{ printf "%s%s (%d)", s, $2, $1; s = ", " }' || true)
        if [ -n "$bad" ]; then
            echo "job $id: $bad"
            return 1
        fi
        [ "$ok" -ge "$want" ] && return 0
        if [ $(($(date +%s) - start)) -ge "$timeout" ]; then
            echo "job $id: not done after $timeout s: $(grep -oE 'JobId=[^ ]+|JobState=[^ ]+' <<<"$lines" | paste -sd' ')"
            return 1
        fi
        sleep 0.3
    done
}
if msg=$(wait_job "$ARRAY_JOB" "$SHARDS" 180); then
    pass "array job $ARRAY_JOB: $SHARDS tasks COMPLETED, ExitCode=0:0 ($(since "$t") s)"
else
    show_logs
    die "array job $ARRAY_JOB: $msg"
fi
if msg=$(wait_job "$MERGE_JOB" 1 120); then
    ARRAY_MERGE_S=$(since "$t")
    pass "merge job $MERGE_JOB COMPLETED, ExitCode=0:0 (array + merge in $ARRAY_MERGE_S s)"
else
    show_logs
    die "merge job $MERGE_JOB: $msg"
fi

# ---------------------------------------------------------------- 5. checks
digest_of() { sed -n 's/^ *"tally_digest": *"\([^"]*\)".*/\1/p' "$1"; }
is_complete() { grep -qE '^ *"complete": *true' "$1"; }

n_shards=$(find "$OUT" -maxdepth 1 -name "$NAME.shard-*-of-$SHARDS.tally" | wc -l)
if [ "$n_shards" -eq "$SHARDS" ]; then
    pass "$SHARDS shard tallies in $OUT"
else
    fail "$n_shards shard tallies in $OUT, expected $SHARDS"
fi
if [ -s "$OUT/$NAME.tally" ]; then
    pass "merged tally $OUT/$NAME.tally exists ($(stat -c %s "$OUT/$NAME.tally") bytes)"
else
    fail "no merged tally $OUT/$NAME.tally"
fi
[ -s "$OUT/summary.json" ] || die "merge job wrote no $OUT/summary.json"
if is_complete "$OUT/summary.json"; then
    pass "merged run is complete"
else
    fail "merged summary.json does not say \"complete\": true"
fi
MERGED=$(digest_of "$OUT/summary.json")
MERGE_LOG_DIGEST=$(cat "$OUT"/logs/merge-*.out | sed -n 's/^merged .* digest \([^ ]*\) -> .*/\1/p')
REPORT_LOG_DIGEST=$(cat "$OUT"/logs/merge-*.out | sed -n 's/^tally digest \([^;]*\);.*/\1/p')
say "merged: summary.json $MERGED, merge log $MERGE_LOG_DIGEST, report log $REPORT_LOG_DIGEST"

t=$(date +%s.%N)
"$FLUORAY" run "$CONFIG" --photons "$PHOTONS" --out "$WORK/single" 2>"$WORK/single.log" </dev/null ||
    { cat "$WORK/single.log"; die "single run failed"; }
SINGLE=$(digest_of "$WORK/single/summary.json")
SINGLE_LOG=$(sed -n 's/^tally digest \([^;]*\);.*/\1/p' "$WORK/single.log")
is_complete "$WORK/single/summary.json" || fail "single run's summary.json is not complete"
say "single run of $PHOTONS photons in $(since "$t") s: digest $SINGLE (log $SINGLE_LOG)"

if [ -n "$MERGED" ] && [ "$MERGED" = "$SINGLE" ] && [ "$MERGE_LOG_DIGEST" = "$SINGLE" ] &&
    [ "$REPORT_LOG_DIGEST" = "$SINGLE" ] && [ "$SINGLE_LOG" = "$SINGLE" ]; then
    pass "merged tally digest $MERGED == single run's $SINGLE"
else
    fail "digests differ: merged $MERGED (merge log $MERGE_LOG_DIGEST, report log $REPORT_LOG_DIGEST) vs single $SINGLE (log $SINGLE_LOG)"
fi
# the outputs computed from the tally alone are the same files
for f in "$WORK"/single/*.csv; do
    b=$(basename "$f")
    if cmp -s "$f" "$OUT/$b"; then
        pass "$b identical in the merged and the single run"
    else
        fail "$b differs between the merged and the single run"
    fi
done

# ---------------------------------------------------------------- 6. as the README submits
# the two .sbatch files straight from the checkout, with no FLUORAY and no fluoray on PATH:
# they find target/release/fluoray in the submit directory
t=$(date +%s.%N)
DIRECT="$WORK/direct"
mkdir -p "$DIRECT"
D_ARRAY=$(cd "$REPO" && env -u FLUORAY PATH=/usr/bin:/bin:/usr/sbin:/sbin sbatch --parsable \
    --array=0-1 --output="$DIRECT/shard-%A_%a.out" scripts/slurm/run_array.sbatch "$CONFIG" 8192 "$DIRECT") ||
    die "direct sbatch of run_array.sbatch failed"
D_ARRAY=${D_ARRAY%%;*}
D_MERGE=$(cd "$REPO" && env -u FLUORAY PATH=/usr/bin:/bin:/usr/sbin:/sbin sbatch --parsable \
    --dependency="afterok:$D_ARRAY" --output="$DIRECT/merge-%j.out" scripts/slurm/merge.sbatch "$CONFIG" 2 "$DIRECT") ||
    die "direct sbatch of merge.sbatch failed"
D_MERGE=${D_MERGE%%;*}
JOBS+=("$D_ARRAY" "$D_MERGE")
if msg=$(wait_job "$D_ARRAY" 2 180) && msg=$(wait_job "$D_MERGE" 1 120); then
    pass "submitted directly (no FLUORAY, no fluoray on PATH): array $D_ARRAY and merge $D_MERGE COMPLETED ($(since "$t") s)"
else
    tail -n 5 "$DIRECT"/*.out 2>/dev/null || true
    fail "direct submission: $msg"
fi
is_complete "$DIRECT/summary.json" 2>/dev/null || fail "direct submission: no complete $DIRECT/summary.json"

# ---------------------------------------------------------------- 7. a failing shard
# an array whose tasks fail (a bad photon count): the merge that depends on it with afterok
# is cancelled (merge.sbatch asks --kill-on-invalid-dep), it does not stay pending for ever
t=$(date +%s.%N)
FAILING="$WORK/failing"
mkdir -p "$FAILING"
F_ARRAY=$(cd "$REPO" && sbatch --parsable --array=0-1 --output="$FAILING/shard-%A_%a.out" \
    scripts/slurm/run_array.sbatch "$CONFIG" not-a-number "$FAILING") || die "sbatch of the failing array failed"
F_ARRAY=${F_ARRAY%%;*}
F_MERGE=$(cd "$REPO" && sbatch --parsable --dependency="afterok:$F_ARRAY" --output="$FAILING/merge-%j.out" \
    scripts/slurm/merge.sbatch "$CONFIG" 2 "$FAILING") || die "sbatch of the dependent merge failed"
F_MERGE=${F_MERGE%%;*}
JOBS+=("$F_ARRAY" "$F_MERGE")
state=""
for _ in $(seq 1 200); do
    state=$(scontrol -o show job "$F_MERGE" 2>/dev/null | grep -oE 'JobState=[A-Z_]+' | head -n 1)
    case "$state" in
        JobState=CANCELLED | JobState=COMPLETED | JobState=FAILED) break ;;
    esac
    sleep 0.3
done
if [ "$state" = "JobState=CANCELLED" ]; then
    pass "a failed shard cancels the dependent merge job $F_MERGE ($(since "$t") s)"
else
    fail "merge job $F_MERGE after a failed shard: ${state:-no state} (expected CANCELLED, not pending for ever)"
fi
[ ! -e "$FAILING/summary.json" ] || fail "a failed run wrote $FAILING/summary.json"

say "timings: install ${INSTALL_S} s, daemons ${DAEMONS_S} s, array + merge ${ARRAY_MERGE_S} s"
[ "$FAILED" -eq 0 ] || exit 1
