#!/usr/bin/env bash
# Create a Python virtual environment with the pinned Mitsuba 3 wheels from PyPI, idempotently.
#   integrations/mitsuba3/setup.sh [VENV_DIR]      # default: build/mitsuba-venv (under the repo)
# Installs mitsuba==3.9.1, drjit==1.5.0, nanobind==2.14.0 (headers the mitsuba wheel lacks),
# numpy and pytest. Nothing is written outside VENV_DIR. Needs Debian's python3-venv
# (scripts/setup-debian.sh) and, for the llvm_ad_rgb variant, libllvm19.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="${1:-$root/build/mitsuba-venv}"
py=/usr/bin/python3
pins=(mitsuba==3.9.1 drjit==1.5.0 nanobind==2.14.0 numpy pytest)

if [ ! -x "$venv/bin/python" ]; then
  echo "setup-mitsuba: creating $venv"
  "$py" -m venv "$venv"
fi
# already there with the pinned versions: nothing to do
if "$venv/bin/python" - <<'PY' 2>/dev/null; then
import importlib.metadata as m, sys
want = {"mitsuba": "3.9.1", "drjit": "1.5.0", "nanobind": "2.14.0"}
sys.exit(0 if all(m.version(k) == v for k, v in want.items()) and m.version("numpy") and m.version("pytest") else 1)
PY
  echo "setup-mitsuba: $venv has ${pins[*]:0:3}"
else
  echo "setup-mitsuba: installing ${pins[*]} into $venv"
  "$venv/bin/python" -m pip install --disable-pip-version-check -q "${pins[@]}"
fi
"$venv/bin/python" -c "import mitsuba, drjit, nanobind; print('setup-mitsuba: mitsuba', mitsuba.__version__, 'drjit', drjit.__version__, 'nanobind', nanobind.__version__)"
