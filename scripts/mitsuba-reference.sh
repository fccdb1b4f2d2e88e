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

# shellcheck source=scripts/reference-venv.sh
. "$repo/scripts/reference-venv.sh"
reference_venv "$name" "$venv" 'import numpy, mitsuba; assert mitsuba.__version__ == "3.9.1"' \
    "mitsuba==3.9.1 and numpy" "mitsuba==3.9.1" "numpy>=1.24,<3"

exec "$py" "$repo/scripts/mitsuba_reference.py" "$@"
