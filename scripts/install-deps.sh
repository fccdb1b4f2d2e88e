#!/usr/bin/env bash
# Installs the Debian/Ubuntu packages Penumbra builds and tests with (or, with --fuzz, those
# make fuzz adds), only those missing.
# Uses apt-get directly as root, sudo otherwise; says what it installed (or that nothing was
# needed). Idempotent: a second run installs nothing and touches no package index.
set -euo pipefail

packages=(
  # toolchain
  g++ make cmake ninja-build pkg-config
  # Vulkan: loader + headers, lavapipe (the CPU driver tests run on), validation layer, tools
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers
  # build-time shader compiler (its --spirv-val runs the SPIR-V validator it carries)
  glslang-tools
  # libraries
  libglm-dev libopenexr-dev libstb-dev libgtest-dev
  # glTF 2.0 parsing (Debian's build is a shared library: it needs no JSON headers)
  libtinygltf-dev
  # JSON reading: penumbra-bench accuracy's Mitsuba results, the tests of --explain=json
  nlohmann-json3-dev
  # penumbra-viewer: window, Vulkan surface and overlay (built only when both are present)
  libglfw3-dev libimgui-dev
  # the viewer's tests run it under a virtual X server
  xvfb xauth
  # bench only: penumbra-bench bvh compares against Embree 3 (skipped when it is missing)
  libembree-dev
)

# `install-deps.sh --fuzz`: only what `make fuzz` needs besides, Debian's clang and its
# libFuzzer runtime (clang 14). The normal build, its tests and CI use GCC and never need them.
if [ "${1:-}" = "--fuzz" ]; then
  packages=(clang libclang-rt-14-dev)
fi

if ! command -v dpkg-query >/dev/null 2>&1; then
  echo "install-deps: this is not a Debian/Ubuntu system; install the equivalents of: ${packages[*]}" >&2
  exit 1
fi

missing=()
for p in "${packages[@]}"; do
  if [ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null)" != "install ok installed" ]; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present, nothing to install"
  exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
  sudo=()
elif command -v sudo >/dev/null 2>&1; then
  sudo=(sudo)
else
  echo "install-deps: missing packages (${missing[*]}) and neither root nor sudo is available" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -q
"${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${missing[*]}"
