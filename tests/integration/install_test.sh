#!/usr/bin/env bash
# find_package(Penumbra) from an install prefix, as a host application would use it:
# cmake --install the build tree into a fresh prefix, configure samples/integration alone
# against it (same generator, build type and compiler), build it, and run the consumer's
# --check (its host-device image against Penumbra's own, bit for bit).
#   install_test.sh <build dir> <samples/integration> <generator> <build type> <c++ compiler> <sanitized ON|OFF>
set -euo pipefail
build=$1 consumer_src=$2 generator=$3 build_type=$4 cxx=$5 sanitized=$6

work=$(mktemp -d "$build/find-package.XXXXXX") # fresh each run; removed when the test passes
prefix=$work/prefix
fail() { echo "FAIL: $*"; echo "(kept $work)"; exit 1; }
step() { # <log name> <command...>: quiet unless it fails
  local rc=0
  "${@:2}" >"$work/$1.log" 2>&1 || rc=$?
  [ $rc -eq 0 ] || { cat "$work/$1.log"; fail "$1: exit $rc"; }
}

step install cmake --install "$build" --prefix "$prefix"
config=$(find "$prefix" -name PenumbraConfig.cmake)
[ -n "$config" ] || fail "no PenumbraConfig.cmake under $prefix"
for f in include/penumbra/renderer.h include/penumbra/vulkan_host.h; do
  [ -f "$prefix/$f" ] || fail "$f was not installed"
done
[ -n "$(find "$prefix" -name libpenumbra.a)" ] || fail "libpenumbra.a was not installed"
[ ! -e "$prefix/bin" ] || fail "executables were installed: $(ls "$prefix/bin")"
grep -rq penumbra_internal "$prefix" && fail "penumbra_internal was exported"
grep -rqE 'penumbra_shaders|penumbra_shared_headers|engine/src' "$prefix/$(dirname "${config#"$prefix"/}")" &&
  fail "the exported targets name build-only libraries or source paths"

step configure cmake -S "$consumer_src" -B "$work/consumer" -G "$generator" -DCMAKE_BUILD_TYPE="$build_type" \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$prefix"
found=$(sed -n 's/^Penumbra_DIR:PATH=//p' "$work/consumer/CMakeCache.txt")
[ "$found" = "$(dirname "$config")" ] || fail "found Penumbra in '$found', not in the prefix"
step build cmake --build "$work/consumer" -j2

if [ "$sanitized" = ON ]; then
  # The exported target linked the sanitizer runtimes in. A host has no Penumbra sanitizer
  # defaults (cmake/sanitizer_defaults.cpp goes into Penumbra's own executables only), and
  # without them LeakSanitizer reports the Vulkan loader's, lavapipe's and the validation
  # layer's blocks from unloaded modules that no suppression can match. Leaks in Penumbra's
  # own code are checked by integration.host-device, which runs the same code in-tree.
  export ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fi
png=$work/consumer.png
"$work/consumer/penumbra-integration" --check --out "$png" || fail "the consumer failed (exit $?)"
# The consumer's --check refuses a black or flat image; the file must also be a real PNG.
[ "$(head -c 8 "$png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || fail "$png is not a PNG"
size=$(stat -c %s "$png")
[ "$size" -gt 4096 ] || fail "$png has only $size bytes: an essentially uniform image"
echo "ok: installed, found in $found, built and checked ($size-byte PNG)"
rm -rf "$work"
