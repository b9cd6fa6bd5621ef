#!/usr/bin/env bash
# The project's main job, from a fresh clone: set up, build (Release), and run it.
# For now: rectsample-estimate on the configuration given (default: a 1x1 light at height 1).
#   scripts/run.sh [rectsample-estimate arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-debian.sh
cmake --preset ci >/dev/null
cmake --build --preset ci --target rectsample-estimate
exec build/ci/tools/rectsample-estimate "$@"
