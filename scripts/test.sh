#!/usr/bin/env bash
# Build and pass the whole test suite, from a fresh clone: set up, then configure + build + test
# the presets `ci` (g++, Release with assertions), `asan` (ASan + UBSan, no recovery), `clang`
# (clang 14, warnings as errors) and `fuzz` (a bounded libFuzzer run), then the Mitsuba 3
# plugin against the pinned PyPI wheels (integrations/mitsuba3/test.sh). After `ci`, the study on a
# real Slurm scheduler (ctest -L slurm: a private single-node cluster; skipped, saying why, when the
# machine does not allow it: not root, no apt to install slurm-wlm and munge).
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
if [[ " ${presets[*]} " == *" ci "* ]]; then
  # The study on a real Slurm scheduler (examples/study/tests/slurm_cluster.sh, ~1.5 min): installs
  # slurm-wlm and munge when missing, runs a private single-node cluster; as root only. It prints a
  # "SKIPPED: ..." line saying why when the machine does not allow it.
  echo "=== the study on a real Slurm scheduler (ctest -L slurm in build/ci)"
  RECTSAMPLE_SLURM_TEST=1 ctest --test-dir build/ci -L slurm -V
fi
if [ $# -eq 0 ]; then
  echo "=== Mitsuba 3 plugin (venv with the pinned PyPI wheels; ctest -L mitsuba)"
  integrations/mitsuba3/test.sh
fi
