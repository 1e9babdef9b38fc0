#!/usr/bin/env bash
# Submit a sharded fluoray run to SLURM: an array of SHARDS tasks (run_array.sbatch), then a
# merge + report job (merge.sbatch) that starts only if every task succeeded
# (--dependency=afterok). Prints the job ids as ARRAY_JOB=<id> and MERGE_JOB=<id>.
#
#   scripts/slurm/submit.sh CONFIG PHOTONS OUT [SHARDS]      (SHARDS default 4)
#
# OUT should be on storage that every node sees; job logs go to OUT/logs/. CONFIG and OUT
# are made absolute, so the jobs do not depend on their working directory. Environment:
#   FLUORAY        the binary (default: fluoray on PATH, else this checkout's target/release/fluoray)
#   SBATCH_ARGS    more sbatch flags for both jobs, e.g. "--partition=long --time=04:00:00"
#   THREADS, CHECKPOINT, EXTRA_ARGS    passed to run_array.sbatch (see there)
set -euo pipefail

usage() { echo "usage: $0 CONFIG PHOTONS OUT [SHARDS]" >&2; exit 2; }
if [ $# -lt 3 ] || [ $# -gt 4 ]; then usage; fi
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
CONFIG=$(realpath "$1")
PHOTONS=$2
mkdir -p "$3/logs"
OUT=$(realpath "$3")
SHARDS=${4:-4}
[ -f "$CONFIG" ] || { echo "submit.sh: $CONFIG: no such file" >&2; exit 2; }
[[ "$SHARDS" =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: SHARDS must be a positive integer" >&2; exit 2; }

if [ -z "${FLUORAY:-}" ]; then
    if command -v fluoray >/dev/null; then
        FLUORAY=$(command -v fluoray)
    elif [ -x "$HERE/../../target/release/fluoray" ]; then
        FLUORAY=$(realpath "$HERE/../../target/release/fluoray")
    else
        echo "submit.sh: no fluoray on PATH and no target/release/fluoray; build it or set FLUORAY" >&2
        exit 2
    fi
fi
export FLUORAY

# shellcheck disable=SC2086 # SBATCH_ARGS is a list of flags
ARRAY_JOB=$(sbatch --parsable ${SBATCH_ARGS:-} --array="0-$((SHARDS - 1))" \
    --job-name="fluoray-$(basename "$CONFIG" .toml)" \
    --output="$OUT/logs/shard-%A_%a.out" \
    "$HERE/run_array.sbatch" "$CONFIG" "$PHOTONS" "$OUT")
ARRAY_JOB=${ARRAY_JOB%%;*}   # --parsable prints id[;cluster]
# shellcheck disable=SC2086
MERGE_JOB=$(sbatch --parsable ${SBATCH_ARGS:-} --dependency="afterok:$ARRAY_JOB" \
    --kill-on-invalid-dep=yes \
    --job-name="fluoray-$(basename "$CONFIG" .toml)-merge" \
    --output="$OUT/logs/merge-%j.out" \
    "$HERE/merge.sbatch" "$CONFIG" "$SHARDS" "$OUT")
MERGE_JOB=${MERGE_JOB%%;*}
echo "ARRAY_JOB=$ARRAY_JOB"
echo "MERGE_JOB=$MERGE_JOB"
echo "submitted $SHARDS shards of $CONFIG ($PHOTONS photons) as job $ARRAY_JOB, merge as job $MERGE_JOB; outputs in $OUT" >&2
