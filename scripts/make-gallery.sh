#!/usr/bin/env bash
# The README's gallery: Penumbra's own textured glTF still life (scripts/make_gallery_scene.py,
# written to docs/gallery/scene) under the OpenEXR project's StageEnvLatLong.exr, in raster,
# hybrid and reference quality at the same exposure (the raster image's automatic one) and
# PBR Neutral tone mapping, into docs/gallery/*.png.
#   scripts/make-gallery.sh [build dir, default build/release]
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/release}
render=$build/samples/render/penumbra-render
out=$root/docs/gallery
python3 "$root/scripts/make_gallery_scene.py" "$out/scene" >/dev/null
common=(--scene "$out/scene/gallery.gltf" --env "$root/tests/data/env/StageEnvLatLong.exr" --width 360 --height 240
        --tonemap pbr-neutral --seed 1 --quiet)
ev=$("$render" "${common[@]}" --spp 4 --exposure auto --stats --out "$out/raster.png" |
     sed -n 's/.*"exposure": {"mode": "auto", "ev": \([-0-9.]*\).*/\1/p')
echo "exposure: $ev EV (metered on the raster image)"
"$render" "${common[@]}" --quality raster --spp 16 --exposure "$ev" --out "$out/raster.png"
"$render" "${common[@]}" --quality hybrid --spp 256 --max-depth 6 --exposure "$ev" --out "$out/hybrid.png"
"$render" "${common[@]/--quiet/--progress}" --quality reference --spp 256 --max-depth 6 --exposure "$ev" \
  --out "$out/reference.png"
ls -l "$out"/*.png
