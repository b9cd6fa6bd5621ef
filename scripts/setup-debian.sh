#!/usr/bin/env bash
# Install the Debian 12 packages rectsample uses, idempotently: packages already installed
# are skipped; nothing is done when all are there. Needs root (or sudo).
#   scripts/setup-debian.sh            # everything (library tests, tools, benchmarks, examples, study)
set -euo pipefail
packages=(
  cmake ninja-build g++ clang libclang-rt-14-dev
  catch2 librapidcheck-dev libbenchmark-dev libglm-dev
  libembree-dev libtbb-dev libtinygltf-dev libopenimageio-dev openimageio-tools
  python3-numpy python3-pandas python3-matplotlib python3-statsmodels
  python3-venv libllvm19
)
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} Debian packages are installed"
  exit 0
fi
echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
