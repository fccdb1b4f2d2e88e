#!/bin/sh
# Rewrites tests/data/tangents/reference.bin: the tangent test meshes and the tangents the
# mikktspace crate gives them (scripts/mikktspace-reference). Needs cargo and crates.io (or
# a cargo cache holding the locked crates). Neither the build nor CI runs it: the file is
# committed, and tests/unit/tangents_test.cpp reads it.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
cargo run --quiet --locked --release --manifest-path "$root/scripts/mikktspace-reference/Cargo.toml" -- \
    "$root/tests/data/tangents/reference.bin"
