// G-buffer pass, fragment stage: the material at this pixel's first hit after its textures
// (base colour with vertex colour and procedural pattern, metallic-roughness, emission), the
// normal map in the vertex tangent frame with the selected shading-normal strategy
// (shared/normal_mapping.h), alpha-mask cut-outs, and the exact hit (triangle and
// barycentrics). Writes the attachments of shared/gbuffer.h; shading is the deferred pass's.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/gbuffer.h"
#include "shared/raster.h"
#include "shared/scene_gpu.h"
#include "lib/textures.glsl"
#include "shared/normal_mapping.h"

// Whether any material is alpha-masked or has a procedural pattern (engine/src/render/
// gpu_scene.h, MaterialFeatures): without a discard in the code, the depth test runs before
// shading and hidden fragments cost nothing.
layout(constant_id = 4) const bool kAnyAlphaMask = true;
layout(constant_id = 5) const bool kAnyPattern = true;

layout(set = 0, binding = kBindRasterMaterials) uniform usamplerBuffer materialTexels;
layout(scalar, push_constant) uniform Push { RasterParams params; };

layout(location = 0) in vec3 inWorldPos;
layout(location = 1) in vec3 inNormal;
layout(location = 2) flat in uvec2 inIds; // triangle, material
layout(location = 3) in vec4 inUv;
layout(location = 4) in vec4 inColor;
layout(location = 5) in vec4 inTangent;
layout(location = 6) in vec2 inBarycentrics;
layout(location = kGBufferHit) out uvec4 outHit;
layout(location = kGBufferSurface) out uvec4 outSurface;
layout(location = kGBufferAlbedo) out uvec4 outAlbedo;
layout(location = kGBufferEmission) out uvec4 outEmission;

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

vec4 baseColorAt(MaterialGpu m, vec3 p, UvGradients g) {
    vec4 base = m.baseColorFactor * inColor;
    if (kAnyPattern && m.pattern == kPatternChecker) {
        ivec3 cell = ivec3(floor(p / m.patternScale));
        if (((cell.x + cell.y + cell.z) & 1) != 0) base.rgb = m.patternColor;
    }
    return base * sampleSlot(m.baseColorTexture, inUv.xy, inUv.zw, g, vec4(1.0), kBaseColorClasses, true);
}

void main() {
    // Derivatives first, in uniform control flow (see lib/textures.glsl).
    UvGradients g = UvGradients(dFdx(inUv.xy), dFdy(inUv.xy), dFdx(inUv.zw), dFdy(inUv.zw));
    vec3 faceNormal = cross(dFdx(inWorldPos), dFdy(inWorldPos));
    MaterialGpu m = loadMaterial(inIds.y);
    vec4 base = baseColorAt(m, inWorldPos, g);
    if (kAnyAlphaMask && (m.flags & kMaterialAlphaMask) != 0u && base.a < m.alphaCutoff) discard;
    vec3 toEye = params.eye - inWorldPos;
    float distance = length(toEye);
    vec3 v = toEye / distance;
    vec3 n = normalize(inNormal);
    vec4 tangent = inTangent;
    if (!gl_FrontFacing) { // the back of a double-sided surface: its whole frame turns over
        n = -n;
        tangent = -tangent;
    }
    float faceLength = length(faceNormal);
    vec3 ng = faceLength > 0.0 ? faceNormal / faceLength : n;
    if (dot(ng, v) < 0.0) ng = -ng; // the geometric normal on the viewer's side
    if (m.normalTexture.location != kNoTexture) {
        vec3 texel = sampleSlot(m.normalTexture, inUv.xy, inUv.zw, g, vec4(0.5, 0.5, 1.0, 1.0), kNormalClasses, false).rgb;
        n = applyTangentSpace(n, tangent, tangentSpaceNormal(texel, m.normalScale));
    }
    n = shadingNormal(params.normalStrategy, n, ng, v);
    vec4 mr = sampleSlot(m.metallicRoughnessTexture, inUv.xy, inUv.zw, g, vec4(1.0), kMetallicRoughnessClasses, false);
    vec3 emitted = m.emissive * sampleSlot(m.emissiveTexture, inUv.xy, inUv.zw, g, vec4(1.0), kEmissiveClasses, true).rgb;
    outHit = uvec4(inIds.x, floatBitsToUint(inBarycentrics), packSnorm2x16(octEncode(ng)));
    outSurface = uvec4(floatBitsToUint(vec3(distance, octEncode(n))), inIds.y);
    outAlbedo = floatBitsToUint(vec4(base.rgb, m.metallic * mr.b));
    outEmission = floatBitsToUint(vec4(emitted, m.roughness * mr.g));
}
