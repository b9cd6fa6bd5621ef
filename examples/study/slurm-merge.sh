#!/bin/bash
# The merge job of a study submitted by slurm-submit.sh (which makes it wait for every array task to
# end): checks the shards' CSVs against their grid and, when every unit is there exactly once, writes
# OUT/merged.csv and the report. Otherwise it fails, listing the missing units by shard; resubmit
# those shards with slurm-submit.sh --out OUT --resubmit K (a new merge comes with them).
#SBATCH --job-name=rectsample-study-merge
set -euo pipefail
out=${1:?usage: sbatch slurm-merge.sh OUT}
case "$out" in /*) ;; *) out="${SLURM_SUBMIT_DIR:-$PWD}/$out" ;; esac
# shellcheck source=/dev/null
source "$out/submit.conf"
echo "slurm-merge.sh: $OUT, job ${SLURM_JOB_ID:-?}, $(date -u +%FT%TZ)"
"$STUDY" progress "$OUT" || true
shopt -s nullglob
csvs=("$OUT"/shard-*/study*.csv)
if [ ${#csvs[@]} -eq 0 ]; then
  echo "slurm-merge.sh: error: no shard wrote a CSV in $OUT (see $OUT/logs/); resubmit: slurm-submit.sh --out $OUT --resubmit 1-$SHARDS" >&2
  exit 2
fi
if ! "$STUDY" report "${csvs[@]}" --out "$REPORT_DIR" --name "$NAME" --merged-csv "$OUT/merged.csv"; then
  echo "slurm-merge.sh: merge refused (above). Resubmit the shards listed: slurm-submit.sh --out $OUT --resubmit K[,K...]" >&2
  exit 2
fi
