#!/usr/bin/env bash
# Independent reference renders of Penumbra's accuracy-benchmark scenes
# (tests/data/accuracy/) with Mitsuba 3: see scripts/mitsuba_reference.py --help.
#
#   scripts/mitsuba-reference.sh [--scene NAME|all] [--out DIR] [--quick] [...]
#
# Makes the virtual environment build/mitsuba-venv on first use (python3 -m venv, then
# pip install mitsuba==3.9.1 and numpy from PyPI) and runs the script with its python,
# passing every argument through. Later runs reuse the environment as it is.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="${PENUMBRA_MITSUBA_VENV:-$repo/build/mitsuba-venv}"  # override for tests only
py="$venv/bin/python"
name="mitsuba-reference.sh"

ready() {
    [ -x "$py" ] && "$py" -c 'import numpy, mitsuba; assert mitsuba.__version__ == "3.9.1"' >/dev/null 2>&1
}

if ! ready; then
    command -v python3 >/dev/null 2>&1 || { echo "$name: error: python3 not found" >&2; exit 1; }
    mkdir -p "$repo/build"
    if ! python3 -m venv "$venv" >/dev/null 2>&1; then
        echo "$name: error: 'python3 -m venv $venv' failed (is the python3-venv package installed?)" >&2
        exit 1
    fi
    log="$venv/pip-install.log"
    echo "$name: installing mitsuba==3.9.1 and numpy into $venv (once)" >&2
    if ! "$venv/bin/python" -m pip install --disable-pip-version-check "mitsuba==3.9.1" "numpy>=1.24,<3" \
        >"$log" 2>&1; then
        echo "$name: error: pip install mitsuba==3.9.1 numpy failed (see $log)" >&2
        exit 1
    fi
    if ! ready; then
        echo "$name: error: $venv has no working mitsuba 3.9.1 after pip install (see $log)" >&2
        exit 1
    fi
fi

exec "$py" "$repo/scripts/mitsuba_reference.py" "$@"
