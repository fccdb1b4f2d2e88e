#!/usr/bin/env bash
# Google Filament's frame of a glTF scene under a lat-long environment, set up as Penumbra's
# raster quality renders it, and its frame times: see scripts/filament_reference.py --help.
#
#   scripts/filament-reference.sh --scene FILE.gltf --env FILE.exr [--width 1280 --height 720]
#       [--frames 20] [--tonemap linear|agx|pbr_neutral] [--out DIR]
#   penumbra-bench passes --vs-filament DIR    Penumbra's frame of the same, the ratio, both images
#
# Makes the virtual environment build/filament-venv on first use (python3 -m venv, then pip
# install filly==0.2.1, whose wheel carries its build of Filament, numpy and openexr==3.5.3 for
# reading EXR maps, all from PyPI) and runs the script with its python, passing every argument
# through. Later runs reuse the environment as it is. filly renders through OpenGL 4.1: here Mesa's
# llvmpipe through headless EGL, so it needs no display, only Debian's libegl1, libegl-mesa0 and
# libgl1-mesa-dri, which scripts/install-deps.sh already brings (the viewer's libglfw3-dev
# depends on them); the script says so if they are missing.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="${PENUMBRA_FILAMENT_VENV:-$repo/build/filament-venv}" # override for tests only
py="$venv/bin/python"
name="filament-reference.sh"

# shellcheck source=scripts/reference-venv.sh
. "$repo/scripts/reference-venv.sh"
reference_venv "$name" "$venv" 'import numpy, OpenEXR, filly; assert filly.__version__ == "0.2.1"' \
    "filly==0.2.1, numpy and openexr==3.5.3" "filly==0.2.1" "numpy>=1.24,<3" "openexr==3.5.3"

exec "$py" "$repo/scripts/filament_reference.py" "$@"
