#!/usr/bin/env bash
# A sharded fluoray run with GNU parallel, on one machine or over ssh hosts: SHARDS shard
# processes, JOBS at a time, then merge + report into OUT (the same files as a single
# `fluoray run`: OUT/<name>.tally, summary.json, PNG, CSV; the tally is bit-identical).
#
#   scripts/parallel/run_shards.sh CONFIG PHOTONS OUT [SHARDS [JOBS]]   (defaults 4, nproc)
#
# Environment: FLUORAY (default: fluoray on PATH, else this checkout's target/release/fluoray),
# THREADS per shard (default 1), PARALLEL_ARGS (more parallel flags, e.g. "--joblog log.txt";
# for ssh hosts sharing OUT, -S with --env for the function `shard` and the variables it
# uses). Shards whose tally is already in OUT (a checkpoint of an interrupted run) resume.
#
# The shard index: `seq 0 N-1 | parallel ... --shard {}/N`. GNU parallel's own job number
# {#} starts at 1; use `{= $_ = $job->seq() - 1 =}` if you need it instead.
set -euo pipefail

usage() { echo "usage: $0 CONFIG PHOTONS OUT [SHARDS [JOBS]]" >&2; exit 2; }
if [ $# -lt 3 ] || [ $# -gt 5 ]; then usage; fi
command -v parallel >/dev/null || { echo "run_shards.sh: GNU parallel not found (apt-get install parallel)" >&2; exit 2; }
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
CONFIG=$1
PHOTONS=$2
OUT=$3
SHARDS=${4:-4}
JOBS=${5:-$(nproc)}
THREADS=${THREADS:-1}
if [ -z "${FLUORAY:-}" ]; then
    if command -v fluoray >/dev/null; then
        FLUORAY=$(command -v fluoray)
    else
        FLUORAY="$HERE/../../target/release/fluoray"
    fi
fi
[ -x "$FLUORAY" ] || command -v "$FLUORAY" >/dev/null ||
    { echo "run_shards.sh: no fluoray binary ($FLUORAY); build it or set FLUORAY" >&2; exit 2; }
NAME=$(basename "$CONFIG" .toml)
mkdir -p "$OUT"
export FLUORAY CONFIG PHOTONS OUT SHARDS THREADS NAME

# One shard; $1 = its index. Resumes from its own tally when one is there.
shard() {
    local tally="$OUT/$NAME.shard-$1-of-$SHARDS.tally" resume=()
    [ -f "$tally" ] && resume=(--resume "$tally")
    "$FLUORAY" run "$CONFIG" --photons "$PHOTONS" --shard "$1/$SHARDS" --out "$OUT" \
        --threads "$THREADS" "${resume[@]}"
}
export -f shard

# --halt now,fail=1: one failed shard stops the rest (they write their tallies on SIGTERM)
# shellcheck disable=SC2086 # PARALLEL_ARGS is a list of flags
seq 0 $((SHARDS - 1)) | parallel --will-cite -j "$JOBS" --halt now,fail=1 --tag ${PARALLEL_ARGS:-} shard {}

"$FLUORAY" merge "$OUT/$NAME".shard-*-of-"$SHARDS".tally -o "$OUT/$NAME.tally"
"$FLUORAY" report "$OUT/$NAME.tally" --out "$OUT"
