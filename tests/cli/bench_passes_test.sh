#!/usr/bin/env bash
# penumbra-bench passes end to end: a bad flag or file is one line naming it (exit 2), and
# --vs-filament with a stand-in for scripts/filament-reference.sh's folder (penumbra-render's
# image as "Filament's", the scene's own camera), so the comparison runs without Filament.
#   bench_passes_test.sh <penumbra-bench> <penumbra-render> <case> <scratch dir>
set -u
bench=$1; render=$2; case=$3; dir=$4/bench-passes-$case
data=$(cd "$(dirname "$0")/../data" && pwd)
rm -rf "$dir"; mkdir -p "$dir"
out=$dir/stdout; err=$dir/stderr
fail() { echo "FAIL ($case): $*"; echo "--- stdout"; cat "$out"; echo "--- stderr"; cat "$err"; exit 1; }
expect_one_line_error() { # <text the line must contain>
  [ "$rc" -eq 2 ] || fail "exit code $rc, expected 2"
  [ "$(wc -l < "$err")" -eq 1 ] || fail "expected exactly one line on stderr"
  grep -qF -- "$1" "$err" || fail "stderr does not mention '$1'"
  echo "ok: exit $rc: $(cat "$err")"
}
case $case in
  bad-flag) "$bench" passes --frobnicate >"$out" 2>"$err"; rc=$?; expect_one_line_error "--frobnicate" ;;
  bad-size) "$bench" passes --width 0 --height 10 >"$out" 2>"$err"; rc=$?; expect_one_line_error "--width" ;;
  width-alone) "$bench" passes --width 64 >"$out" 2>"$err"; rc=$?; expect_one_line_error "--height" ;;
  missing-scene) "$bench" passes --scene "$dir/none.gltf" >"$out" 2>"$err"; rc=$?; expect_one_line_error "none.gltf" ;;
  missing-env) "$bench" passes --env "$dir/none.exr" >"$out" 2>"$err"; rc=$?; expect_one_line_error "none.exr" ;;
  no-filament-dir) "$bench" passes --vs-filament "$dir" >"$out" 2>"$err"; rc=$?
    expect_one_line_error "filament.json" ;;
  scene) "$bench" passes --scene "$data/gltf/emissive_quad.gltf" --env "$data/env/gradient_32x16.hdr" \
      --width 32 --height 24 --frames 2 >"$out" 2>"$err"; rc=$?
    [ $rc -eq 0 ] || fail "exit $rc"
    [ ! -s "$err" ] || fail "printed on standard error (a validation message?)"
    grep -q "^32x24: frame [0-9.]* ms wall clock" "$out" || fail "no frame line for 32x24"
    grep -q "^  gbuffer " "$out" || fail "no pass table"
    ! grep -q "^640x360" "$out" || fail "rendered the default sizes too"
    echo ok ;;
  vs-filament)
    "$render" --scene "$data/gltf/emissive_quad.gltf" --env "$data/env/gradient_32x16.hdr" --width 40 --height 30 \
      --quiet --out "$dir/filament.png" >"$out" 2>"$err" || fail "penumbra-render failed"
    cat > "$dir/filament.json" <<JSON
{"scene": "$data/gltf/emissive_quad.gltf", "environment": "$data/env/gradient_32x16.hdr",
 "environment_intensity": 1.0, "environment_rotation_degrees": 0.0, "width": 40, "height": 30,
 "penumbra_tonemap": "none", "median_ms": 10.0, "min_ms": 8.0, "frames": 3, "filly_version": "stand-in",
 "image": "filament.png",
 "camera": {"source": "the scene's camera 0", "position": [0, 0, 1], "target": [0, 0, 0], "up": [0, 1, 0],
            "yfov": 1.5707963, "znear": 0.01, "zfar": 100}}
JSON
    "$bench" passes --vs-filament "$dir" --scene "$data/env/../gltf/emissive_quad.gltf" >"$out" 2>"$err"; rc=$?
    [ $rc -eq 0 ] || fail "exit $rc"
    [ ! -s "$err" ] || fail "printed on standard error (a validation message?)"
    grep -q "the same as Penumbra's own camera 0" "$out" || fail "camera not recognised as the scene's"
    grep -q "^Penumbra: first frame .*3 frames after it" "$out" || fail "not Filament's frame count"
    grep -q "^Ratio Penumbra / Filament: median [0-9.]*, fastest [0-9.]*" "$out" || fail "no ratio line"
    [ -s "$dir/penumbra_vs_filament.png" ] && [ -s "$dir/penumbra.png" ] && [ -s "$dir/penumbra_vs_filament.json" ] ||
      fail "missing outputs"
    # 80 x 30: the two 40 x 30 images side by side (the PNG header's width and height).
    [ "$(od -An -tx1 -j16 -N8 "$dir/penumbra_vs_filament.png" | tr -d ' \n')" = "000000500000001e" ] ||
      fail "side-by-side image is not 80x30"
    "$bench" passes --vs-filament "$dir" --scene "$data/product/product.gltf" >"$out" 2>"$err"; rc=$?
    expect_one_line_error "was rendered from" ;;
  *) echo "unknown case $case"; exit 1 ;;
esac
