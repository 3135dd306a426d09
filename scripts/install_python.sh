#!/usr/bin/env bash
# Installs the Python module omniwbc from build/ into Debian's /usr/bin/python3
# (its dist-packages under /usr/local), so `/usr/bin/python3 -c "import omniwbc"`
# works without PYTHONPATH. Skipped when the build has no Python module.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
if ! ls "$build"/python/omniwbc/_omniwbc*.so > /dev/null 2>&1; then
  echo "omniwbc: no Python module in $build (OMNIWBC_WITH_PYTHON=OFF?): not installed"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO cmake --install "$build" --component python > /dev/null
/usr/bin/python3 -c "import omniwbc, sys; print('omniwbc: Python module installed:', omniwbc.__file__)"
