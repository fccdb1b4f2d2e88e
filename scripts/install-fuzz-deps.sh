#!/usr/bin/env bash
# Installs what `make fuzz` needs on top of scripts/install-deps.sh: Debian's clang and its
# libFuzzer runtime (clang 14 on Debian 12). Only for fuzzing: the normal build, its tests
# and CI use GCC and never need these. Installs only what is missing; idempotent.
set -euo pipefail

packages=(clang libclang-rt-14-dev)

if ! command -v dpkg-query >/dev/null 2>&1; then
  echo "install-fuzz-deps: this is not a Debian/Ubuntu system; install clang with libFuzzer (${packages[*]})" >&2
  exit 1
fi

missing=()
for p in "${packages[@]}"; do
  if [ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null)" != "install ok installed" ]; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-fuzz-deps: all ${#packages[@]} packages present, nothing to install"
  exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
  sudo=()
elif command -v sudo >/dev/null 2>&1; then
  sudo=(sudo)
else
  echo "install-fuzz-deps: missing packages (${missing[*]}) and neither root nor sudo is available" >&2
  exit 1
fi

echo "install-fuzz-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -q
"${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "install-fuzz-deps: installed ${missing[*]}"
