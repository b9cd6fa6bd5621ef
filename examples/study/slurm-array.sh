#!/bin/bash
# One task of the study's Slurm array: shard SLURM_ARRAY_TASK_ID of the study submitted into OUT by
# slurm-submit.sh (which wrote OUT/submit.conf: the shard count, the study's options). Submit with
# slurm-submit.sh; to rerun tasks K, L by hand (slurm-submit.sh --resubmit K,L does this and a merge):
#   sbatch --array=K,L --output=OUT/logs/shard-%a-%A.log examples/study/slurm-array.sh OUT
# The shard's CSV resumes: a rerun skips the units already written.
#SBATCH --job-name=rectsample-study
set -euo pipefail
out=${1:?usage: sbatch --array=K --output=OUT/logs/shard-%a-%A.log slurm-array.sh OUT (OUT: see slurm-submit.sh)}
case "$out" in /*) ;; *) out="${SLURM_SUBMIT_DIR:-$PWD}/$out" ;; esac
[ -f "$out/submit.conf" ] || { echo "slurm-array.sh: error: $out/submit.conf not found (submit with slurm-submit.sh --out $out)" >&2; exit 2; }
# shellcheck source=/dev/null
source "$out/submit.conf"
K=${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array=K (K in 1..$SHARDS)}
if [ "$K" -lt 1 ] || [ "$K" -gt "$SHARDS" ]; then
  echo "slurm-array.sh: error: task $K is not a shard of this study (1..$SHARDS)" >&2
  exit 2
fi
echo "slurm-array.sh: shard $K/$SHARDS of $OUT, job ${SLURM_JOB_ID:-?} on $(hostname -s), $(date -u +%FT%TZ)"
exec "$STUDY" --scale "$SCALE" --threads "${SLURM_CPUS_PER_TASK:-$CPUS}" --shard "$K/$SHARDS" \
  --out "$OUT/shard-$K" --cache "$OUT/references" --no-report "${STUDY_ARGS[@]}"
