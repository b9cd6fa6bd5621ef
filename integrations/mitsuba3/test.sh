#!/usr/bin/env bash
# Set up, build and test the Mitsuba 3 plugin from a fresh clone (what CI runs for it):
#   integrations/mitsuba3/test.sh [BUILD_DIR]     # default build/mitsuba
# Debian packages (python3-venv, libllvm19) come from scripts/setup-debian.sh; the wheels from
# PyPI into build/mitsuba-venv (setup.sh). Builds with -j1 (the plugin is one file).
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${1:-build/mitsuba}"
scripts/setup-debian.sh
integrations/mitsuba3/setup.sh
cmake -S integrations/mitsuba3 -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DRECTSAMPLE_MITSUBA_PYTHON="$PWD/build/mitsuba-venv/bin/python"
cmake --build "$build" -j1
ctest --test-dir "$build" -L mitsuba --output-on-failure
