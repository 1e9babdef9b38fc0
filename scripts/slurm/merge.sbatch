#!/usr/bin/env bash
# Merge the N shard tallies of run_array.sbatch into OUT/<name>.tally and write the run's
# outputs from it (fluoray report: OUT/summary.json, map PNG, CSV spectra), as a single
# `fluoray run` would. Submit it after the array with --dependency=afterok:ARRAY_JOB_ID
# (submit.sh does).
#
#   sbatch --dependency=afterok:1234 scripts/slurm/merge.sbatch CONFIG SHARDS OUT
#
# Arguments win over the environment (CONFIG, SHARDS, OUT; FLUORAY as in run_array.sbatch:
# PATH, else target/release/fluoray of the submit directory).
# If a shard fails, afterok can never be satisfied: --kill-on-invalid-dep (below) has SLURM
# cancel this job then instead of leaving it pending for ever.
# CONFIG only names the run (<name> = its file stem); the scene is rebuilt from the config
# stored in the tally. Fails (exit 2) unless all N shards are there, unless ALLOW_PARTIAL=1:
# then it merges what there is and the report is marked incomplete.
#
#SBATCH --job-name=fluoray-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --mem=2G
#SBATCH --kill-on-invalid-dep=yes
#SBATCH --output=slurm-%j.out
set -euo pipefail

CONFIG=${1:-${CONFIG:-}}
SHARDS=${2:-${SHARDS:-}}
OUT=${3:-${OUT:-}}

die() { echo "merge.sbatch: $*" >&2; exit 2; }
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
[ -n "$SHARDS" ] || die "no SHARDS (argument 2 or \$SHARDS)"
[ -n "$OUT" ] || die "no OUT (argument 3 or \$OUT)"

NAME=$(basename "$CONFIG" .toml)
shopt -s nullglob
INPUTS=("$OUT/$NAME".shard-*-of-"$SHARDS".tally)
shopt -u nullglob
echo "merging ${#INPUTS[@]} of $SHARDS shards of $NAME in $OUT"
if [ "${#INPUTS[@]}" -ne "$SHARDS" ] && [ "${ALLOW_PARTIAL:-0}" != 1 ]; then
    die "found ${#INPUTS[@]} of $SHARDS shard tallies ($OUT/$NAME.shard-*-of-$SHARDS.tally); set ALLOW_PARTIAL=1 to merge them anyway"
fi
[ "${#INPUTS[@]}" -gt 0 ] || die "no shard tallies in $OUT"

"$FLUORAY" merge "${INPUTS[@]}" -o "$OUT/$NAME.tally"
"$FLUORAY" report "$OUT/$NAME.tally" --out "$OUT"
