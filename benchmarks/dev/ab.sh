#!/usr/bin/env bash
# A/B timing of the working tree's headers against those of a git revision, in one process
# (benchmarks/dev/ab.cpp): for judging a change smaller than the machine's drift between runs.
#   benchmarks/dev/ab.sh [REV (default HEAD)] [ROUNDS (default 400)]
# Flags as rectsample-bench (-O2 -march=x86-64-v2). Needs g++ and Google Benchmark's headers
# (the bank generator includes them; scripts/setup-debian.sh installs both).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
rev="${1:-HEAD}"
rounds="${2:-400}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
git -C "$root" rev-parse --verify --quiet "$rev^{commit}" > /dev/null || { echo "ab.sh: no such revision: $rev" >&2; exit 2; }
mkdir -p "$work/old"
git -C "$root" archive "$rev" include/rectsample | tar -x -C "$work/old"
mv "$work/old/include/rectsample" "$work/old/rso"
# the revision's headers under their own namespace and include prefix
find "$work/old/rso" -name '*.hpp' -exec sed -i \
    -e 's/namespace rectsample\b/namespace rectsample_old/g' -e 's/rectsample::/rectsample_old::/g' \
    -e 's/#include <rectsample\//#include <rso\//g' {} +
g++ -std=c++17 -O2 -march=x86-64-v2 -I"$root/include" -I"$work/old" "$root/benchmarks/dev/ab.cpp" \
    -o "$work/ab" -lbenchmark
echo "working tree against $rev ($(git -C "$root" rev-parse --short "$rev"))"
"$work/ab" "$rounds"
