#!/bin/bash
# The study on a Slurm cluster: one command submits the array (one task per shard, all sharing one
# reference cache under OUT) and the merge job. docs/study.md, "Running on a cluster".
#
#   examples/study/slurm-submit.sh --out DIR [--scale memo] [--shards N] [--cpus-per-task C]
#       [--time T] [--report-dir DIR] [--name NAME] [sbatch options...] [-- rectsample-study options...]
#   examples/study/slurm-submit.sh --out DIR --resubmit K[,K...|K-L] [sbatch options...]
#   examples/study/rectsample-study progress DIR          # units done per shard, from the CSVs
#
# DIR (absolute, or relative to where you stand; on a file system the nodes share) receives:
#   submit.conf            what the tasks run (written once; --resubmit reads it)
#   shard-K/study.csv      shard K's rows (resumable) and study.grid.json, its grid record
#   references/            the shared reference cache
#   logs/                  shard-K-<job>.log per task, merge-<job>.log
#   merged.csv             every unit once, in grid order (written by the merge when complete)
#   report/NAME.md         the report (--report-dir to put it elsewhere)
# The merge waits for every task to end (afterany), then refuses, listing the missing units by
# shard, unless every shard is complete: resubmit those shards with --resubmit (the CSVs resume,
# skipping the units already written), which submits a new merge.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
usage() {
  sed -n '5,8p' "$0" | sed 's/^# \{0,1\}//' >&2
  echo "(more: the comment at the top of $0, docs/study.md \"Running on a cluster\")" >&2
  exit 2
}
die() { echo "slurm-submit.sh: error: $*" >&2; exit 2; }

out="" scale=memo shards=32 cpus=2 time_limit=04:00:00 report_dir="" name=study resubmit=""
sbatch_args=() study_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=${2:?--out DIR}; shift 2 ;;
    --out=*) out=${1#*=}; shift ;;
    --scale) scale=${2:?--scale S}; shift 2 ;;
    --shards) shards=${2:?--shards N}; shift 2 ;;
    --cpus-per-task) cpus=${2:?--cpus-per-task C}; shift 2 ;;
    --time) time_limit=${2:?--time T}; shift 2 ;;
    --report-dir) report_dir=${2:?--report-dir DIR}; shift 2 ;;
    --name) name=${2:?--name NAME}; shift 2 ;;
    --resubmit) resubmit=${2:?--resubmit K[,K...]}; shift 2 ;;
    -h|--help) usage ;;
    --) shift; study_args=("$@"); break ;;
    *) sbatch_args+=("$1"); shift ;;
  esac
done
[ -n "$out" ] || usage
command -v sbatch >/dev/null || die "sbatch not found: run this on a Slurm submit host"
out=$(realpath -m -- "$out")
conf="$out/submit.conf"
study="$here/rectsample-study"

if [ -n "$resubmit" ]; then
  [ -f "$conf" ] || die "$conf not found: --resubmit continues a study submitted with --out $out"
  [ ${#study_args[@]} -eq 0 ] || die "--resubmit takes no rectsample-study options (they are in $conf)"
  extra=("${sbatch_args[@]}")
  # shellcheck source=/dev/null
  source "$conf"
  sbatch_args=("${SBATCH_ARGS[@]}" "${extra[@]}")  # the first submission's sbatch options, then these
  [[ "$resubmit" =~ ^[0-9]+(-[0-9]+)?(,[0-9]+(-[0-9]+)?)*$ ]] || die "--resubmit wants K, K,L or K-L, got '$resubmit'"
  for part in ${resubmit//,/ }; do
    for k in ${part//-/ }; do
      { [ "$k" -ge 1 ] && [ "$k" -le "$SHARDS" ]; } || die "shard $k is not in 1..$SHARDS (this study has $SHARDS shards)"
    done
  done
  array=$resubmit
else
  [[ "$shards" =~ ^[1-9][0-9]*$ ]] || die "--shards wants a positive integer, got '$shards'"
  [[ "$cpus" =~ ^[1-9][0-9]*$ ]] || die "--cpus-per-task wants a positive integer, got '$cpus'"
  if [ -f "$conf" ]; then
    die "$out already holds a submitted study ($conf): to rerun some of its shards use --resubmit K; for a new study use another --out"
  fi
  [ -n "$report_dir" ] || report_dir="$out/report"
  report_dir=$(realpath -m -- "$report_dir")
  # the grid must resolve before anything is queued (renderer, scenes, methods): a dry run of shard 1
  "$study" --scale "$scale" --shard "1/$shards" --out "$out/shard-1" "${study_args[@]}" --dry-run >/dev/null \
    || die "rectsample-study refused these options (above); nothing submitted"
  mkdir -p "$out/logs" "$out/references" "$report_dir"
  {
    echo "# written by slurm-submit.sh on $(date -u +%FT%TZ); read by slurm-array.sh, slurm-merge.sh and --resubmit"
    printf 'STUDY=%q\nOUT=%q\nSCALE=%q\nSHARDS=%q\nCPUS=%q\nTIME_LIMIT=%q\nREPORT_DIR=%q\nNAME=%q\n' \
      "$study" "$out" "$scale" "$shards" "$cpus" "$time_limit" "$report_dir" "$name"
    printf 'STUDY_ARGS=('; for a in "${study_args[@]}"; do printf ' %q' "$a"; done; printf ' )\n'
    printf 'SBATCH_ARGS=('; for a in "${sbatch_args[@]}"; do printf ' %q' "$a"; done; printf ' )\n'
  } > "$conf.tmp"
  mv "$conf.tmp" "$conf"
  # shellcheck source=/dev/null
  source "$conf"
  sbatch_args=("${SBATCH_ARGS[@]}")
  array="1-$SHARDS"
fi
mkdir -p "$OUT/logs"

jobid() { local id; id=$("$@") || exit 1; echo "${id%%;*}"; }
array_id=$(jobid sbatch --parsable --job-name=rectsample-study --array="$array" --cpus-per-task="$CPUS" \
  --time="$TIME_LIMIT" --output="$OUT/logs/shard-%a-%A.log" "${sbatch_args[@]}" "$here/slurm-array.sh" "$OUT")
merge_id=$(jobid sbatch --parsable --job-name=rectsample-study-merge --dependency="afterany:$array_id" \
  --cpus-per-task=1 --time="$TIME_LIMIT" --output="$OUT/logs/merge-%j.log" "${sbatch_args[@]}" \
  "$here/slurm-merge.sh" "$OUT")
echo "$array_id" >> "$OUT/array-jobs"
echo "$merge_id" >> "$OUT/merge-jobs"
cat <<EOF
slurm-submit.sh: submitted shard(s) $array of $SHARDS as array job $array_id, and merge job $merge_id
  (it runs once every task has ended, and merges if every shard is complete)
  progress:  $study progress $OUT
  logs:      $OUT/logs/
  report:    $REPORT_DIR/$NAME.md, merged CSV: $OUT/merged.csv
  a task failed or was cancelled? resubmit it (it resumes):  $0 --out $OUT --resubmit K
EOF
