#!/usr/bin/env bash
# Renders a fixed set of 44 small frames (every quality, the lens and the gather, every debug
# view, each environment kind and sampling strategy, glTF scenes, tone maps, encodings, BRDF
# models, samplers) as PNG and EXR with two penumbra-render binaries, and compares the files
# byte for byte: the check that a change which must not alter an image (a refactor) did not.
#   scripts/compare-renders.sh OLD_PENUMBRA_RENDER NEW_PENUMBRA_RENDER [OUT_DIR]
# Build the old binary from the commit before the change (a git worktree). Exit code 0 when
# every file is identical, 1 otherwise (the differing files are listed), 2 on bad usage.
set -u
[ $# -ge 2 ] || { echo "usage: $0 OLD_PENUMBRA_RENDER NEW_PENUMBRA_RENDER [OUT_DIR]" >&2; exit 2; }
old=$1; new=$2; out=${3:-$(mktemp -d -t penumbra-compare.XXXXXX)}
data=$(cd "$(dirname "$0")/../tests/data" && pwd)
env=$data/env/OrientationLatLong.exr
export LP_NATIVE_VECTOR_WIDTH=256 PENUMBRA_VALIDATION=1

render_all() { # <binary> <dir>
  local bin=$1 dir=$2 failed=0
  mkdir -p "$dir"
  c() {
    local name=$1; shift
    for ext in png exr; do
      "$bin" --width 80 --height 48 "$@" --out "$dir/$name.$ext" >/dev/null 2>"$dir/$name.$ext.err" ||
        { echo "render failed: $name.$ext ($bin): $(cat "$dir/$name.$ext.err")"; failed=1; }
    done
  }
  c raster --spp 4
  c raster1 --spp 1
  c hybrid --quality hybrid --spp 4
  c reference --quality reference --spp 4 --max-depth 3
  c thinlens --quality reference --spp 4 --aperture 0.1 --aperture-blades 6 --focus-distance 5
  c hybridlens --quality hybrid --spp 3 --aperture 0.2 --focus-at 40,30
  c gatherhy --quality hybrid --dof gather --aperture 0.2 --focus-at 40,30 --spp 2
  c gatherra --quality raster --dof gather --aperture 0.2 --focus-at 40,30 --spp 2
  for v in depth shading-normal geometric-normal base-color metallic roughness specular emission material-id \
    triangle-id barycentrics; do
    c dv-$v --debug-view $v --spp 2
  done
  c pathlen --quality reference --debug-view path-length --spp 2
  c envraster --env "$env" --env-rotation 30 --spp 2
  c envref --env "$env" --quality reference --spp 4
  c envsphere --env-sky --quality reference --env-sampling sphere --sampling nee --spp 4
  c envuniform --env-color 0.5,0.6,0.7 --quality reference --spp 4
  c envunifforce --env-color 0.5,0.6,0.7 --quality reference --spp 4 \
    --force-effect environment-sampling,skybox,punctual-lights,normal-mapping
  c cube64 --env-cube-size 64 --spp 2
  c noenv --no-env --spp 2
  c noenvref --no-env --quality reference --spp 2
  c emissive --scene "$data/gltf/emissive_quad.gltf" --quality reference --spp 4
  c emissivera --scene "$data/gltf/emissive_quad.gltf" --spp 2
  c emissivebrdf --scene "$data/gltf/emissive_quad.gltf" --quality hybrid --sampling brdf --spp 4
  c furnace --scene "$data/accuracy/furnace_spheres.gltf" --quality reference --spp 4
  c demolike --scene "$data/accuracy/demo_like.gltf" --quality hybrid --spp 4
  c aces --tonemap aces --exposure 1 --spp 2
  c reinhard --tonemap reinhard --output-encoding pow22 --spp 2
  c linear --output-encoding linear --spp 2
  c exact --output-encoding srgb-exact --spp 2
  c energy --energy-compensation --quality reference --spp 2
  c energyra --energy-compensation --brdf ggx-correlated --spp 2
  c blinn --brdf blinn-phong --normal-strategy flip --spp 2
  c micro --normal-strategy microfacet --quality reference --spp 2
  c indep --sampler independent --quality reference --spp 3 --seed 7
  c fastbvh --bvh-quality fast --quality reference --spp 2 --roulette-depth 1 --clamp 4
  c cam --camera 0 --seed 3 --spp 3 --quality hybrid
  return $failed
}

render_all "$old" "$out/old" || exit 1
render_all "$new" "$out/new" || exit 1
differ=0 files=0
for f in "$out"/old/*.png "$out"/old/*.exr; do
  files=$((files + 1))
  cmp -s "$f" "$out/new/$(basename "$f")" || { echo "differs: $(basename "$f")"; differ=$((differ + 1)); }
done
echo "$files files in $out: $differ differ"
[ $differ -eq 0 ]
