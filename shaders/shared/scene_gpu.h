// Scene data as the GPU sees it: vertices and materials (storage buffers) and the
// per-frame lighting uniforms. World space, metres; radiance in linear RGB.
#ifndef PENUMBRA_SHARED_SCENE_GPU_H
#define PENUMBRA_SHARED_SCENE_GPU_H
#include "shared/compat.h"
#include "shared/textures.h"

PENUMBRA_GPU_BEGIN

// One vertex, pulled by gl_VertexIndex (no vertex input state) from a buffer the path
// tracers read too, as kVertexTexels R32G32B32A32_UINT texels (lib/vertices.glsl): on lavapipe
// a texel fetch costs far fewer instructions than a storage-buffer load at per-lane addresses
// (docs/techniques.md 5.12). 80 bytes.
const uint kVertexTexels = 5;
struct VertexGpu {
    vec3 position; // world space
    vec3 normal;   // world space, unit length
    vec4 tangent;  // world space xyz, w = handedness; (1, 0, 0, 1) when the mesh has none
    vec2 uv0;
    vec2 uv1;
    vec4 color;    // linear RGBA, multiplies the base colour; 1 when the mesh has none
    uint material; // index into the material buffer
    uint pad0;
};
PENUMBRA_GPU_SIZE(VertexGpu, 80);
PENUMBRA_GPU_OFFSET(VertexGpu, position, 0);
PENUMBRA_GPU_OFFSET(VertexGpu, normal, 12);
PENUMBRA_GPU_OFFSET(VertexGpu, tangent, 24);
PENUMBRA_GPU_OFFSET(VertexGpu, uv0, 40);
PENUMBRA_GPU_OFFSET(VertexGpu, uv1, 48);
PENUMBRA_GPU_OFFSET(VertexGpu, color, 56);
PENUMBRA_GPU_OFFSET(VertexGpu, material, 72);

// Matches penumbra::Procedural.
const uint kPatternPlain = 0;
const uint kPatternChecker = 1;

// MaterialGpu::flags
const uint kMaterialAlphaMask = 1;  // alphaMode MASK: cut out below alphaCutoff
const uint kMaterialAlphaBlend = 2; // alphaMode BLEND (shaded as opaque so far)
const uint kMaterialDoubleSided = 4;

// glTF metallic-roughness, factors and textures. 256 bytes.
struct MaterialGpu {
    vec4 baseColorFactor; // linear RGBA
    vec3 emissive;        // emissiveFactor * emissiveStrength, linear
    float metallic;
    float roughness;
    float normalScale;
    float occlusionStrength;
    float alphaCutoff;
    vec3 specularColor;   // KHR_materials_specular colour factor
    float specularFactor; // 0: pure Lambert
    vec3 patternColor;    // Procedural::Checker: second colour
    float patternScale;   // Procedural::Checker: cell size, metres
    uint pattern;         // kPattern*
    uint flags;           // kMaterial*
    uint shadeKey;        // which shade kernel of the wavefront path tracer shades it (shared/wavefront.h)
    uint pad1;
    TextureSlotGpu baseColorTexture;
    TextureSlotGpu metallicRoughnessTexture;
    TextureSlotGpu normalTexture;
    TextureSlotGpu occlusionTexture;
    TextureSlotGpu emissiveTexture;
};
PENUMBRA_GPU_SIZE(MaterialGpu, 256);
// The raster pass reads materials as 16 R32G32B32A32_UINT texels each (loadMaterial in
// raster.frag: lavapipe loads a storage buffer one lane and one word at a time): these
// offsets are the texels' and components' places.
PENUMBRA_GPU_OFFSET(MaterialGpu, baseColorFactor, 0);
PENUMBRA_GPU_OFFSET(MaterialGpu, emissive, 16);
PENUMBRA_GPU_OFFSET(MaterialGpu, metallic, 28);
PENUMBRA_GPU_OFFSET(MaterialGpu, roughness, 32);
PENUMBRA_GPU_OFFSET(MaterialGpu, normalScale, 36);
PENUMBRA_GPU_OFFSET(MaterialGpu, occlusionStrength, 40);
PENUMBRA_GPU_OFFSET(MaterialGpu, alphaCutoff, 44);
PENUMBRA_GPU_OFFSET(MaterialGpu, specularColor, 48);
PENUMBRA_GPU_OFFSET(MaterialGpu, specularFactor, 60);
PENUMBRA_GPU_OFFSET(MaterialGpu, patternColor, 64);
PENUMBRA_GPU_OFFSET(MaterialGpu, patternScale, 76);
PENUMBRA_GPU_OFFSET(MaterialGpu, pattern, 80);
PENUMBRA_GPU_OFFSET(MaterialGpu, flags, 84);
PENUMBRA_GPU_OFFSET(MaterialGpu, shadeKey, 88);
PENUMBRA_GPU_OFFSET(MaterialGpu, baseColorTexture, 96);
PENUMBRA_GPU_OFFSET(MaterialGpu, metallicRoughnessTexture, 128);
PENUMBRA_GPU_OFFSET(MaterialGpu, normalTexture, 160);
PENUMBRA_GPU_OFFSET(MaterialGpu, occlusionTexture, 192);
PENUMBRA_GPU_OFFSET(MaterialGpu, emissiveTexture, 224);
const uint kMaterialTexels = 16;

const uint kLightDirectional = 0u;
const uint kLightPoint = 1u;
const uint kLightSpot = 2u;
// A set of light kinds: bit kLight* for each kind (the shaders keep code for these only).
const uint kLightKindsAll = 7u;
// The light count a shader reads from SceneUniforms::lightCount at run time, where a pass
// does not fix it as a constant: up to kLightCountMaxConstant lights the deferred pass's
// loop has a constant trip count (on lavapipe a loop with a run-time count runs its body once
// more than that count, masked: a whole BRDF evaluation for one light).
const uint kLightCountAtRunTime = 0xFFFFFFFFu;
const uint kLightCountMaxConstant = 8u;

// A KHR_lights_punctual light in world space. 64 bytes.
struct LightGpu {
    vec3 position;    // point, spot
    uint type;        // kLight*
    vec3 direction;   // the direction the light travels (directional, spot), unit length
    float range;      // point, spot: 0 is infinite
    vec3 intensity;   // colour x intensity: candela (point, spot) or lux (directional)
    float spotScale;  // spot: 1 / (cos inner - cos outer), glTF's smooth cone falloff
    float spotOffset; // spot: -cos outer x spotScale
    uint pad0;
    uint pad1;
    uint pad2;
};
PENUMBRA_GPU_SIZE(LightGpu, 64);
// Read as four R32G32B32A32_UINT texels (loadLight in lib/shading.glsl): a storage-buffer
// load on lavapipe is one lane and one word at a time.
PENUMBRA_GPU_OFFSET(LightGpu, position, 0);
PENUMBRA_GPU_OFFSET(LightGpu, type, 12);
PENUMBRA_GPU_OFFSET(LightGpu, direction, 16);
PENUMBRA_GPU_OFFSET(LightGpu, range, 28);
PENUMBRA_GPU_OFFSET(LightGpu, intensity, 32);
PENUMBRA_GPU_OFFSET(LightGpu, spotScale, 44);
PENUMBRA_GPU_OFFSET(LightGpu, spotOffset, 48);
const uint kLightTexels = 4;

// Lighting for the frame. 32 bytes.
struct SceneUniforms {
    vec3 ambientSky;    // radiance of the upper hemisphere
    uint lightCount;    // LightGpu entries
    vec3 ambientGround; // radiance of the lower hemisphere
    uint pad0;
};
PENUMBRA_GPU_SIZE(SceneUniforms, 32);

PENUMBRA_GPU_END
#endif
