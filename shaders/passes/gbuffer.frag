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

layout(set = 0, binding = kBindRasterMaterials) uniform usamplerBuffer materialTexels;
#include "lib/materials.glsl"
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

void main() {
    // Derivatives first, in uniform control flow (see lib/textures.glsl).
    UvGradients g = UvGradients(dFdx(inUv.xy), dFdy(inUv.xy), dFdx(inUv.zw), dFdy(inUv.zw));
    vec3 faceNormal = cross(dFdx(inWorldPos), dFdy(inWorldPos));
    MaterialGpu m = loadMaterial(inIds.y);
    vec4 base = baseColorAt(m, inWorldPos, inColor, inUv.xy, inUv.zw, g);
    if (kAnyAlphaMask && (m.flags & kMaterialAlphaMask) != 0u && base.a < m.alphaCutoff) discard;
    vec3 toEye = params.eye - inWorldPos;
    float distance = length(toEye);
    vec3 v = toEye / distance;
    // Corner normals that cancel (or are zero) leave the geometric one (below).
    bool noNormal = !(dot(inNormal, inNormal) > 1e-30);
    vec3 n = noNormal ? vec3(0.0, 0.0, 1.0) : normalize(inNormal);
    vec4 tangent = inTangent;
    if (!gl_FrontFacing) { // the back of a double-sided surface: its whole frame turns over
        n = -n;
        tangent = -tangent;
    }
    float faceLength = length(faceNormal);
    vec3 ng = faceLength > 0.0 ? faceNormal / faceLength : n;
    if (dot(ng, v) < 0.0) ng = -ng; // the geometric normal on the viewer's side
    if (noNormal) n = ng;
    MaterialPoint mp = materialPoint(m, n, tangent, ng, v, inUv.xy, inUv.zw, g, params.normalStrategy);
    outHit = uvec4(inIds.x, floatBitsToUint(inBarycentrics), packSnorm2x16(octEncode(ng)));
    outSurface = uvec4(floatBitsToUint(vec3(distance, octEncode(mp.n))), inIds.y);
    outAlbedo = floatBitsToUint(vec4(base.rgb, mp.diffuse ? kGBufferDiffuseOnly : mp.metallic));
    outEmission = floatBitsToUint(vec4(mp.emitted, mp.roughness));
}
