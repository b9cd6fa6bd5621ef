#!/bin/bash
# The memo's full scale on a Slurm cluster: one array task per shard, all sharing one reference cache
# (on a shared file system), then one merge job:
#   sbatch --array=1-32 examples/study/slurm-array.sh
#   sbatch --dependency=afterok:<array job id> --wrap \
#     "examples/study/rectsample-study report study-full/shard-*/study.csv --out docs/results --name study-full"
#SBATCH --job-name=rectsample-study
#SBATCH --cpus-per-task=2
#SBATCH --time=04:00:00
#SBATCH --output=study-full/slurm-%A_%a.log
set -euo pipefail
N=${SLURM_ARRAY_TASK_COUNT:?run with sbatch --array=1-N}
K=${SLURM_ARRAY_TASK_ID}
exec examples/study/rectsample-study --scale memo --threads "${SLURM_CPUS_PER_TASK:-2}" \
  --shard "${K}/${N}" --out "study-full/shard-${K}" --cache study-full/references --no-report "$@"
