#!/usr/bin/env bash
# One shard of a fluoray run per array task. Task K of an array 0..N-1 traces shard K of N
# (`--shard auto/N`: fluoray reads K from SLURM_ARRAY_TASK_ID) and writes
# OUT/<name>.shard-K-of-N.tally plus OUT/<name>.shard-K-of-N.summary.json. Merge them with
# merge.sbatch (submit.sh submits both, the merge after the array succeeded).
#
#   sbatch --array=0-7 scripts/slurm/run_array.sbatch CONFIG PHOTONS OUT
#   CONFIG=... PHOTONS=... OUT=... sbatch --array=0-7 scripts/slurm/run_array.sbatch
#
# Arguments win over the environment. Other knobs (environment):
#   FLUORAY      the binary (default: fluoray on PATH, else target/release/fluoray of the
#                directory sbatch was run in, e.g. this checkout)
#   THREADS      transport threads (default: SLURM_CPUS_PER_TASK, else 1); results do not
#                depend on it
#   CHECKPOINT   seconds between checkpoint tallies (default 600)
#   EXTRA_ARGS   more `fluoray run` flags, e.g. "--seed 7 --set cap.phosphor.volume_fraction=0.1"
#                (the merge job needs nothing of them: the tallies carry their config)
#
# A task that finds its own shard tally already in OUT (a checkpoint left by a task that
# was cancelled, pre-empted or ran out of time: fluoray writes it on SIGTERM) resumes from
# it; so resubmitting the same array finishes an interrupted run. Use a fresh OUT for a
# different run. The array size is the shard count: ids must be 0..N-1 (a throttle such as
# --array=0-63%8 is fine).
#
# The --time and --mem below are hints for a shard of about an hour: `fluoray plan CONFIG
# --until ...` prints the values for your run; override them on the sbatch command line.
#
#SBATCH --job-name=fluoray-shard
#SBATCH --array=0-3
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --mem=2G
#SBATCH --output=slurm-%A_%a.out
#SBATCH --signal=B:TERM@120
set -euo pipefail

CONFIG=${1:-${CONFIG:-}}
PHOTONS=${2:-${PHOTONS:-}}
OUT=${3:-${OUT:-}}
CHECKPOINT=${CHECKPOINT:-600}
THREADS=${THREADS:-${SLURM_CPUS_PER_TASK:-1}}

die() { echo "run_array.sbatch: $*" >&2; exit 2; }
# sbatch runs a copy of this script from its spool directory: look for the binary on PATH,
# then in the directory the job was submitted from
if [ -z "${FLUORAY:-}" ]; then
    if command -v fluoray >/dev/null; then
        FLUORAY=$(command -v fluoray)
    elif [ -x "${SLURM_SUBMIT_DIR:-.}/target/release/fluoray" ]; then
        FLUORAY="${SLURM_SUBMIT_DIR:-.}/target/release/fluoray"
    else
        die "no fluoray on PATH and no ${SLURM_SUBMIT_DIR:-.}/target/release/fluoray; build it (cargo build --release) or set FLUORAY"
    fi
fi
[ -n "$CONFIG" ] || die "no CONFIG (argument 1 or \$CONFIG)"
[ -n "$PHOTONS" ] || die "no PHOTONS (argument 2 or \$PHOTONS)"
[ -n "$OUT" ] || die "no OUT (argument 3 or \$OUT)"
[ -n "${SLURM_ARRAY_TASK_ID:-}" ] || die "not an array task (submit with sbatch --array=0-N-1)"
SHARDS=${SLURM_ARRAY_TASK_COUNT:?}
if [ "${SLURM_ARRAY_TASK_MIN:-0}" != 0 ] || [ "${SLURM_ARRAY_TASK_MAX:-$((SHARDS - 1))}" != $((SHARDS - 1)) ]; then
    die "array ids must be 0..N-1 (got ${SLURM_ARRAY_TASK_MIN}..${SLURM_ARRAY_TASK_MAX} for $SHARDS tasks)"
fi

NAME=$(basename "$CONFIG" .toml)
TALLY="$OUT/$NAME.shard-$SLURM_ARRAY_TASK_ID-of-$SHARDS.tally"
RESUME=()
if [ -f "$TALLY" ]; then
    echo "resuming from $TALLY"
    RESUME=(--resume "$TALLY")
fi
mkdir -p "$OUT"
echo "shard $SLURM_ARRAY_TASK_ID of $SHARDS on $(hostname): $FLUORAY run $CONFIG --photons $PHOTONS"
# exec: fluoray itself receives SLURM's SIGTERM (scancel, time limit) and writes its tally
# shard before it exits (130)
# shellcheck disable=SC2086 # EXTRA_ARGS is a list of flags
exec "$FLUORAY" run "$CONFIG" --photons "$PHOTONS" --shard "auto/$SHARDS" --out "$OUT" \
    --threads "$THREADS" --checkpoint-every "$CHECKPOINT" "${RESUME[@]}" ${EXTRA_ARGS:-}
