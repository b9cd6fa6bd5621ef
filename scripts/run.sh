#!/usr/bin/env bash
# The project's main job, from a fresh clone: set up, build (Release), run the memo's study at
# the default scale (about 10 minutes on 2 cores: all 8 Cornell-bank scenes at reduced size and
# counts, methods aa, as, sr, sr-cos), analyse it, and print where the report is.
#   scripts/run.sh                     # the default study
#   scripts/run.sh --scale memo        # the memo's full scale (hours; see docs/study.md)
#   scripts/run.sh --analytic          # the analytic study (exact per-configuration error, seconds)
#   scripts/run.sh --help              # every option
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-debian.sh
cmake --preset ci >/dev/null
cmake --build --preset ci --target rectsample-render rectsample-study-analytic
exec examples/study/rectsample-study --renderer build/ci/examples/render/rectsample-render \
  --analytic-tool build/ci/examples/study/rectsample-study-analytic "$@"
