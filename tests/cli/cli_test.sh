#!/usr/bin/env bash
# penumbra-render end to end: exit codes, one-line errors, no output file on failure.
#   cli_test.sh <penumbra-render> <case> <scratch dir>
set -u
bin=$1; case=$2; dir=$3/$case
rm -rf "$dir"; mkdir -p "$dir"
out=$dir/stdout; err=$dir/stderr
fail() { echo "FAIL ($case): $*"; echo "--- stdout"; cat "$out"; echo "--- stderr"; cat "$err"; exit 1; }
expect_one_line_error() { # <expected exit code> <text the line must contain> <file that must not exist>
  [ "$rc" -eq "$1" ] || fail "exit code $rc, expected $1"
  [ "$(wc -l < "$err")" -eq 1 ] || fail "expected exactly one line on stderr"
  grep -qF -- "$2" "$err" || fail "stderr does not mention '$2'"
  [ ! -e "$3" ] || fail "$3 was written"
  echo "ok: exit $rc: $(cat "$err")"
}
case $case in
  bad-out-dir) "$bin" --out /nonexistent/dir/x.png >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "/nonexistent/dir/x.png" /nonexistent/dir/x.png ;;
  negative-width) "$bin" --width -5 --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "--width" "$dir/x.png" ;;
  unknown-option) "$bin" --frobnicate --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "--frobnicate" "$dir/x.png" ;;
  bad-extension) "$bin" --out "$dir/x.jpg" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 ".jpg" "$dir/x.jpg" ;;
  bad-device) "$bin" --device no-such-device --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "no-such-device" "$dir/x.png" ;;
  bad-camera) "$bin" --camera 3 --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "camera 3 does not exist" "$dir/x.png" ;;
  scene) "$bin" --scene "$(dirname "$0")/../data/gltf/emissive_quad.gltf" --width 32 --height 32 --out "$dir/x.png" \
      >"$out" 2>"$err"; rc=$?
    [ $rc -eq 0 ] || fail "exit $rc"; [ -s "$dir/x.png" ] || fail "no image"; echo ok ;;
  missing-scene) "$bin" --scene "$dir/none.gltf" --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "none.gltf" "$dir/x.png" ;;
  corrupt-scene) printf '{"asset": {"version": "2.0"}, "meshes": [' > "$dir/bad.gltf"
    "$bin" --scene "$dir/bad.gltf" --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "bad.gltf" "$dir/x.png" ;;
  env-map) "$bin" --env "$(dirname "$0")/../data/env/OrientationLatLong.exr" --env-rotation 90 --env-intensity 2 \
      --width 32 --height 32 --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    [ $rc -eq 0 ] || fail "exit $rc"; [ -s "$dir/x.png" ] || fail "no image"
    grep -q "loaded .*OrientationLatLong.exr: [0-9]*x[0-9]* EXR lat-long map, channels " "$err" \
      || fail "no line reporting the loaded map and its channels"; cat "$err" ;;
  env-damaged) "$bin" --env "$(dirname "$0")/../data/damaged-exr/oom_exr" --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "oom_exr" "$dir/x.png" ;;
  env-hdr) "$bin" --env "$(dirname "$0")/../data/env/gradient_32x16.hdr" --width 32 --height 32 --out "$dir/x.png" \
      >"$out" 2>"$err"; rc=$?
    [ $rc -eq 0 ] || fail "exit $rc"; [ -s "$dir/x.png" ] || fail "no image"
    grep -q "loaded .*gradient_32x16.hdr: 32x16 Radiance HDR lat-long map, channels R, G, B" "$err" \
      || fail "no line reporting the loaded map"; cat "$err" ;;
  env-hdr-damaged) for f in truncated-header truncated-pixels absurd-size garbage-after-magic; do
      "$bin" --env "$(dirname "$0")/../data/damaged-hdr/$f.hdr" --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
      expect_one_line_error 2 "$f.hdr" "$dir/x.png"; done ;;
  env-conflict) "$bin" --env-sky --no-env --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "at most one" "$dir/x.png" ;;
  env-bad-color) "$bin" --env-color 1,nan,2 --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "--env-color" "$dir/x.png" ;;
  help) "$bin" --help >"$out" 2>"$err"; rc=$?
    [ $rc -eq 0 ] || fail "exit $rc"; grep -q -- "--list-devices" "$out" || fail "usage lacks --list-devices"; echo ok ;;
  version) "$bin" --version >"$out" 2>"$err"; rc=$?
    [ $rc -eq 0 ] || fail "exit $rc"; grep -q '^penumbra-render [0-9]*\.[0-9]*\.[0-9]*$' "$out" || fail "no version line"
    grep -q '^device: ' "$out" && grep -q '^driver: ' "$out" || fail "no device and driver"; cat "$out" ;;
  progress) "$bin" --quality reference --width 96 --height 64 --spp 48 --progress --out "$dir/x.png" >"$out" 2>"$err"
    rc=$?; [ $rc -eq 0 ] || fail "exit $rc"; [ -s "$dir/x.png" ] || fail "no image"
    # Not a terminal: a line a second past the first second (none if the render was quicker),
    # then the summary, which is always there once a line was shown.
    if grep -q 'samples .*elapsed, .* left' "$err"; then
      tail -n 1 "$err" | grep -q '^penumbra-render: 48 samples of 96x64 in ' || fail "no summary line"
      grep -q $'\r' "$err" && fail "carriage returns when stderr is not a terminal"
    fi
    cat "$err" ;;
  quiet) "$bin" --quality reference --width 96 --height 64 --spp 48 --progress --quiet --out "$dir/x.png" \
      >"$out" 2>"$err"; rc=$?
    [ $rc -eq 0 ] || fail "exit $rc"; [ -s "$dir/x.png" ] || fail "no image"; [ ! -s "$err" ] || fail "--quiet printed"
    echo ok ;;
  cancel) # Ctrl+C once the progress line shows the render has started: exit 130, nothing written.
    "$bin" --quality reference --width 256 --height 256 --spp 4096 --progress --out "$dir/x.png" >"$out" 2>"$err" &
    pid=$!
    for _ in $(seq 1 600); do grep -q 'samples' "$err" && break; sleep 0.1; done
    grep -q 'samples' "$err" || { kill -9 $pid; fail "no progress line within 60 s"; }
    kill -INT $pid; wait $pid; rc=$?
    [ $rc -eq 130 ] || fail "exit code $rc, expected 130"
    tail -n 1 "$err" | grep -q 'cancelled .*nothing written' || fail "the last line does not say it was cancelled"
    [ ! -e "$dir/x.png" ] || fail "x.png was written"; ls "$dir" | grep -q tmp && fail "temporary file left behind"
    tail -n 1 "$err" ;;
  list-devices) "$bin" --list-devices >"$out" 2>"$err"; rc=$?
    [ $rc -eq 0 ] || fail "exit $rc"; grep -q "usable" "$out" || fail "no usable device listed"; cat "$out" ;;
  stats) "$bin" --width 64 --height 48 --spp 4 --stats --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    [ $rc -eq 0 ] || fail "exit $rc"
    head -c 8 "$dir/x.png" | od -An -tx1 | grep -q "89 50 4e 47 0d 0a 1a 0a" || fail "x.png is not a PNG"
    for k in '"passes"' '"gbuffer"' '"deferred"' '"encode"' '"gpu_total_ms"' '"cpu_ms"' '"features"' '"skipped"'; do
      grep -q "$k" "$out" || fail "stats lack $k"; done
    ls "$dir" | grep -q tmp && fail "temporary file left behind"
    cat "$out" ;;
  exposure-auto) "$bin" --width 32 --height 24 --exposure auto --tonemap agx --stats --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    [ $rc -eq 0 ] || fail "exit $rc"
    for k in '"exposure": {"mode": "auto", "ev": ' '"metered_ev": ' '"log_average_luminance": ' '"metered_pixels": 768' \
             '"tonemap": "agx"' '"name": "exposure"'; do
      grep -qF "$k" "$out" || fail "stats lack $k"; done
    grep -q '"metered_ev": -16.000000\|"metered_ev": 16.000000' "$out" && fail "the demo's EV is at the clamp"
    cat "$out" ;;
  bad-exposure) "$bin" --exposure automatic --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "--exposure" "$dir/x.png" ;;
  explain) "$bin" --explain --quality reference --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    [ $rc -eq 0 ] || fail "exit $rc"; [ ! -e "$dir/x.png" ] || fail "--explain rendered an image"
    grep -q '^simulated:' "$out" && grep -q '^skipped:' "$out" || fail "no simulated/skipped sections"
    grep -q 'environment-sampling (table)' "$out" || fail "the demo's sky is not sampled by its table"
    grep -q 'gbuffer .*reference paths start at the camera' "$out" || fail "no reason for the skipped G-buffer"
    cat "$out" ;;
  explain-json) "$bin" --explain=json --env-color 1,1,1 --quality reference >"$out" 2>"$err"; rc=$?
    [ $rc -eq 0 ] || fail "exit $rc"
    python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); a={e["effect"]:e for e in j["active"]}; \
assert a["environment-sampling"]["mode"]=="uniform", a; assert "skybox" in {e["effect"] for e in j["skipped"]}' "$out" \
      || fail "bad explain JSON"; echo ok ;;
  bad-force-effect) "$bin" --force-effect bvh --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "--force-effect" "$dir/x.png" ;;
  fault-oom) PENUMBRA_FAULT=alloc:1 "$bin" --width 16 --height 16 --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 1 "out of device memory" "$dir/x.png" ;;
  fault-device-lost) PENUMBRA_FAULT=device-lost:6 "$bin" --width 16 --height 16 --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 1 "VK_ERROR_DEVICE_LOST" "$dir/x.png"
    grep -q "cannot be used any more" "$err" || fail "does not say the renderer is finished" ;;
  bad-limit) "$bin" --limit frobs=3 --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "unknown limit 'frobs'" "$dir/x.png" ;;
  limit-hit) "$bin" --scene "$(dirname "$0")/../data/gltf/emissive_quad.gltf" --limit file-bytes=100 \
      --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "over the limit file-bytes = 100" "$dir/x.png" ;;
  exr) "$bin" --width 32 --height 32 --out "$dir/x.exr" >"$out" 2>"$err"; rc=$?
    [ $rc -eq 0 ] || fail "exit $rc"
    head -c 4 "$dir/x.exr" | od -An -tx1 | grep -q "76 2f 31 01" || fail "x.exr is not an EXR"; echo ok ;;
  debug-view) "$bin" --quality raster --debug-view shading-normal --width 32 --height 32 --stats --out "$dir/x.png" \
      >"$out" 2>"$err"; rc=$?
    [ $rc -eq 0 ] || fail "exit $rc"
    grep -q '"debug_view": "shading-normal"' "$out" || fail "stats lack the debug view"
    head -c 8 "$dir/x.png" | od -An -tx1 | grep -q "89 50 4e 47 0d 0a 1a 0a" || fail "x.png is not a PNG"; echo ok ;;
  bad-debug-view) "$bin" --debug-view normals --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "--debug-view" "$dir/x.png" ;;
  bad-quality) "$bin" --quality best --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "--quality" "$dir/x.png" ;;
  reference) "$bin" --quality reference --max-depth 3 --sampling nee --aperture 0.1 --focus-distance 6 \
      --aperture-blades 6 --width 32 --height 24 --spp 2 --stats --out "$dir/x.png" \
      >"$out" 2>"$err"; rc=$?
    [ $rc -eq 0 ] || fail "exit $rc"
    grep -q '"path"' "$out" || fail "stats lack the path pass"
    grep -q '"node_visits"' "$out" || fail "stats lack the path counters"
    head -c 8 "$dir/x.png" | od -An -tx1 | grep -q "89 50 4e 47 0d 0a 1a 0a" || fail "x.png is not a PNG"; echo ok ;;
  bad-max-depth) "$bin" --quality reference --max-depth 0 --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "--max-depth" "$dir/x.png" ;;
 hybrid) "$bin" --quality hybrid --width 32 --height 24 --spp 2 --env-sky --stats --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    [ $rc -eq 0 ] || fail "exit $rc"
    grep -q '"path"' "$out" || fail "stats lack the path pass"; echo ok ;;
  bad-blades) "$bin" --quality reference --aperture-blades 2 --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "--aperture-blades" "$dir/x.png" ;;
  bad-sampling) "$bin" --quality reference --sampling light --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "--sampling" "$dir/x.png" ;;
  dof-gather) "$bin" --quality hybrid --dof gather --aperture 0.2 --focus-at 16,20 --width 32 --height 24 --spp 2 \
      --stats --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    [ $rc -eq 0 ] || fail "exit $rc"
    grep -q '"dof"' "$out" || fail "stats lack the dof pass"; echo ok ;;
  bad-focus-at) "$bin" --quality reference --focus-at 12 --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "--focus-at" "$dir/x.png" ;;
  focus-at-sky) "$bin" --quality reference --focus-at 10,0 --width 32 --height 24 --out "$dir/x.png" \
      >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "no surface" "$dir/x.png" ;;
  env-sphere) "$bin" --quality reference --env-sampling sphere --sampling nee --env-sky --width 32 --height 24 --spp 2 \
      --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    [ $rc -eq 0 ] || fail "exit $rc"; echo ok ;;
  bad-env-sampling) "$bin" --quality reference --env-sampling cdf --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "--env-sampling" "$dir/x.png" ;;
  bad-clamp) "$bin" --quality reference --clamp -2 --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "--clamp" "$dir/x.png" ;;
  bad-dof) "$bin" --dof blur --out "$dir/x.png" >"$out" 2>"$err"; rc=$?
    expect_one_line_error 2 "--dof" "$dir/x.png" ;;
  *) echo "unknown case $case"; exit 2 ;;
esac
