#!/usr/bin/env bash
# Build and pass the whole test suite, from a fresh clone: set up, then configure + build + test
# the presets `ci` (g++, Release with assertions), `asan` (ASan + UBSan, no recovery), `clang`
# (clang 14, warnings as errors) and `fuzz` (a bounded libFuzzer run), then the Mitsuba 3
# plugin against the pinned PyPI wheels (integrations/mitsuba3/test.sh).
#   scripts/test.sh            # all of it
#   scripts/test.sh ci         # one preset
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-debian.sh
presets=("$@")
[ ${#presets[@]} -eq 0 ] && presets=(ci asan clang fuzz)
for p in "${presets[@]}"; do
  echo "=== workflow preset: $p"
  cmake --workflow --preset "$p"
done
if [ $# -eq 0 ]; then
  echo "=== Mitsuba 3 plugin (venv with the pinned PyPI wheels; ctest -L mitsuba)"
  integrations/mitsuba3/test.sh
fi
