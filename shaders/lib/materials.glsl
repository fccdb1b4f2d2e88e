// Materials as the shaders read them: MaterialGpu from its texels (the including shader
// declares `materialTexels`, a usamplerBuffer over MaterialGpu[]), and the base colour with
// vertex colour, procedural pattern and texture. Its specialisation constants (kSpecAnyAlphaMask
// and kSpecAnyPattern, shared/spec_constants.h) say whether any material of the scene is
// alpha-masked or has a pattern (engine/src/render/gpu_scene.h, MaterialFeatures), so that without them
// there is no discard (the depth test then runs before shading) and no pattern code.
#ifndef PENUMBRA_LIB_MATERIALS_GLSL
#define PENUMBRA_LIB_MATERIALS_GLSL
#include "lib/textures.glsl"
#include "shared/normal_mapping.h"
#include "shared/scene_gpu.h"

layout(constant_id = kSpecAnyAlphaMask) const bool kAnyAlphaMask = true;
layout(constant_id = kSpecAnyPattern) const bool kAnyPattern = true;

// Two texels of a material: a texture slot (shared/textures.h gives the places).
TextureSlotGpu loadSlot(int t) {
    uvec4 a = texelFetch(materialTexels, t), b = texelFetch(materialTexels, t + 1);
    return TextureSlotGpu(a.x, a.y, uintBitsToFloat(uvec3(a.z, a.w, b.x)), uintBitsToFloat(b.yzw));
}

// Material i from its 16 texels (the offsets in shared/scene_gpu.h).
MaterialGpu loadMaterial(uint i) {
    int t = int(i * kMaterialTexels);
    uvec4 t1 = texelFetch(materialTexels, t + 1), t2 = texelFetch(materialTexels, t + 2);
    uvec4 t3 = texelFetch(materialTexels, t + 3), t4 = texelFetch(materialTexels, t + 4);
    uvec4 t5 = texelFetch(materialTexels, t + 5);
    return MaterialGpu(uintBitsToFloat(texelFetch(materialTexels, t)), uintBitsToFloat(t1.xyz),
                       uintBitsToFloat(t1.w), uintBitsToFloat(t2.x), uintBitsToFloat(t2.y), uintBitsToFloat(t2.z),
                       uintBitsToFloat(t2.w), uintBitsToFloat(t3.xyz), uintBitsToFloat(t3.w),
                       uintBitsToFloat(t4.xyz), uintBitsToFloat(t4.w), t5.x, t5.y, t5.z, t5.w, loadSlot(t + 6),
                       loadSlot(t + 8), loadSlot(t + 10), loadSlot(t + 12), loadSlot(t + 14));
}

// The base colour (linear RGBA) at world point p with vertex colour `color`.
vec4 baseColorAt(MaterialGpu m, vec3 p, vec4 color, vec2 uv0, vec2 uv1, UvGradients g) {
    vec4 base = m.baseColorFactor * color;
    if (kAnyPattern && m.pattern == kPatternChecker) {
        ivec3 cell = ivec3(floor(p / m.patternScale));
        if (((cell.x + cell.y + cell.z) & 1) != 0) base.rgb = m.patternColor;
    }
    return base * sampleSlot(m.baseColorTexture, uv0, uv1, g, vec4(1.0), kBaseColorClasses, true);
}

// What shading needs of the material at a point beyond its base colour, after textures.
struct MaterialPoint {
    vec3 n; // the shading normal: the normal map in the tangent frame, then the normal strategy
    float metallic;
    float roughness;
    vec3 emitted;
    bool diffuse; // the switch strategy gave up the mapped normal: shade as Lambert about n (= ng)
};

// n and tangent are the interpolated ones, already turned over on a back face; ng is the
// geometric normal on the viewer's side, v the unit direction toward the viewer.
MaterialPoint materialPoint(MaterialGpu m, vec3 n, vec4 tangent, vec3 ng, vec3 v, vec2 uv0, vec2 uv1, UvGradients g,
                            uint normalStrategy) {
    if (m.normalTexture.location != kNoTexture) {
        vec3 texel = sampleSlot(m.normalTexture, uv0, uv1, g, vec4(0.5, 0.5, 1.0, 1.0), kNormalClasses, false).rgb;
        n = applyTangentSpace(n, tangent, tangentSpaceNormal(texel, m.normalScale));
    }
    vec4 mr = sampleSlot(m.metallicRoughnessTexture, uv0, uv1, g, vec4(1.0), kMetallicRoughnessClasses, false);
    vec3 emitted = m.emissive * sampleSlot(m.emissiveTexture, uv0, uv1, g, vec4(1.0), kEmissiveClasses, true).rgb;
    bool diffuse = normalStrategy == kNormalStrategySwitch && normalMapSwitchesToDiffuse(n, ng, v);
    float roughness = m.roughness * mr.g;
    vec3 ns = shadingNormal(normalStrategy, n, ng, v, roughness * roughness);
    return MaterialPoint(ns, m.metallic * mr.b, roughness, emitted,
                         diffuse);
}

#endif
