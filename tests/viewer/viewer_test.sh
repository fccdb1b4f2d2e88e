#!/usr/bin/env bash
# penumbra-viewer end to end under Xvfb with lavapipe and validation on (the viewer fails on
# any validation message).
#   viewer_test.sh <penumbra-viewer> <penumbra-render> <penumbra-image-diff> <case> <scratch dir>
set -u
viewer=$1; render=$2; diff=$3; case=$4; dir=$5/$case
data=$(cd "$(dirname "$0")/../data" && pwd)
rm -rf "$dir"; mkdir -p "$dir"; cd "$dir"
fail() { echo "FAIL ($case): $*"; for f in viewer.out viewer.err render.err; do [ -f $f ] && { echo "--- $f"; cat $f; }; done; exit 1; }
command -v xvfb-run >/dev/null || fail "xvfb-run is missing (Debian package xvfb; scripts/install-deps.sh installs it)"
run_viewer() { xvfb-run -a -s "-screen 0 1280x800x24" "$viewer" "$@" >viewer.out 2>viewer.err; }
# The viewer's screenshot after N frames of 1 sample against penumbra-render's single frame
# of N samples: the same accumulation, so the raster golden tolerance holds (in fact: equal).
matches_render() { # <frames> <penumbra-render options...>
  local frames=$1; shift
  run_viewer --no-overlay --frames "$frames" --screenshot shot.png --width 128 --height 128 --spp 1 "$@" \
    || fail "viewer exit $?"
  "$render" --width 128 --height 128 --spp "$frames" "$@" --out ref.png 2>render.err || fail "render exit $?"
  "$diff" shot.png ref.png --levels 5 --fraction 0.001 || fail "the screenshot differs from penumbra-render's image"
  [ -s shot.exr ] || fail "no EXR of the accumulation"
  grep -q "validation" viewer.err && fail "validation messages"
  cat viewer.out
}
case $case in
  matches-render) matches_render 30 ;;
  # UNORM swapchain with the shader's encoding, and a data view on an _SRGB swapchain.
  pow22) matches_render 4 --output-encoding pow22 ;;
  data-view) matches_render 2 --debug-view shading-normal ;;
  resize-and-bad-drop)
    printf '{"asset": {"version": "2.0"}, "meshes": [' > bad.gltf
    cp "$data/damaged-exr/oom_exr" damaged.exr
    cp "$data/damaged-hdr/truncated-pixels.hdr" damaged.hdr
    run_viewer --frames 30 --width 128 --height 128 --resize-at 8:160x96 --drop-at 12:bad.gltf \
      --drop-at 16:damaged.exr --drop-at 18:damaged.hdr --drop-at 20:"$data/env/OrientationLatLong.exr" \
      --drop-at 24:"$data/env/gradient_32x16.hdr" --screenshot shot.png || fail "viewer exit $?"
    grep -q "bad.gltf: .*(kept demo scene)" viewer.err || fail "no error line for the bad scene"
    grep -q "damaged.exr: .*(kept demo scene)" viewer.err || fail "no error line for the damaged map"
    grep -q "damaged.hdr: truncated Radiance HDR.*(kept demo scene)" viewer.err || fail "no error line for the damaged .hdr"
    grep -q "loaded .*OrientationLatLong.exr: .* EXR lat-long map, channels " viewer.err \
      || fail "the good map did not load after the bad ones"
    grep -q "loaded .*gradient_32x16.hdr: 32x16 Radiance HDR lat-long map" viewer.err || fail "the .hdr map did not load"
    grep -q "validation" viewer.err && fail "validation messages"
    "$diff" shot.png --size 160x96 || fail "the screenshot is not the resized window's"
    cat viewer.err viewer.out ;;
  env-sliders) # the panel's environment sliders change the render settings: no scene preparation
    run_viewer --no-overlay --frames 6 --screenshot shot.png --width 128 --height 128 --spp 1 --env-at 2:2.5,70 \
      || fail "viewer exit $?"
    grep -q "6 spp accumulated\|; 4 spp accumulated" viewer.out || fail "no accumulation figure"
    grep -q "; 4 spp accumulated; 1 scene preparation(s)" viewer.out \
      || fail "the slider change restarted nothing or prepared the scene again"
    "$render" --width 128 --height 128 --spp 4 --env-intensity 2.5 --env-rotation 70 --out ref.png 2>render.err \
      || fail "render exit $?"
    "$diff" shot.png ref.png --levels 5 --fraction 0.001 || fail "the screenshot differs from penumbra-render's image"
    grep -q "validation" viewer.err && fail "validation messages"
    cat viewer.out ;;
  bad-flag)
    "$viewer" --frames many >viewer.out 2>viewer.err; rc=$?
    [ $rc -eq 2 ] || fail "exit $rc, expected 2"
    [ "$(wc -l < viewer.err)" -eq 1 ] && grep -q -- "--frames" viewer.err || fail "expected one line naming --frames"
    cat viewer.err ;;
  *) fail "unknown case" ;;
esac
echo "ok: $case"
