// Deferred pass: each pixel's shading from the G-buffer (shared/gbuffer.h) under the punctual
// lights, the light from all around (the prefiltered environment or the hemispherical
// ambient) and its emission (lib/shading.glsl), the skybox where nothing was hit, or one
// G-buffer channel (kView); then folds it into the running mean and M2.
// The view, the BRDF model, whether the environment lights the scene, the punctual lights'
// count and kinds, and whether this is the first sample are specialisation constants:
// lavapipe runs both sides of every branch, so each combination is its own pipeline with
// only its own code.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/brdf.h"
#include "shared/deferred.h"
#include "shared/gbuffer.h"
#include "shared/scene_gpu.h"
#include "shared/spec_constants.h"
#include "shared/env_lighting.h"

layout(constant_id = kSpecDeferredView) const uint kView = kViewShaded;
layout(constant_id = kSpecDeferredBrdfModel) const uint kBrdfModel = kBrdfGgx;
layout(constant_id = kSpecDeferredEnvironmentLit) const uint kEnvironmentLit = 0u;
layout(constant_id = kSpecDeferredEnergyCompensation) const bool kEnergyCompensation = false; // shared/brdf.h, BrdfSurface::energyBoost
layout(constant_id = kSpecDeferredSkybox) const bool kSkybox = true; // the background reads the skybox (else: no environment, black)
layout(constant_id = kSpecDeferredLightCount) const uint kLightCount = kLightCountAtRunTime;
layout(constant_id = kSpecDeferredLightKinds) const uint kLightKinds = kLightKindsAll;
layout(constant_id = kSpecDeferredFirstSample) const bool kFirstSample = false; // sample 0: nothing to read
layout(constant_id = kSpecDeferredTiles) const uint kTiles = kDeferredTilesAll; // the list it shades

layout(local_size_x = kDeferredTile, local_size_y = kDeferredTile) in;
layout(set = 0, binding = kBindDeferredGBuffer + kGBufferHit, rgba32ui) uniform readonly uimage2D hitImage;
layout(set = 0, binding = kBindDeferredGBuffer + kGBufferSurface, rgba32ui) uniform readonly uimage2D surfaceImage;
layout(set = 0, binding = kBindDeferredGBuffer + kGBufferAlbedo, rgba32ui) uniform readonly uimage2D albedoImage;
layout(set = 0, binding = kBindDeferredGBuffer + kGBufferEmission, rgba32ui) uniform readonly uimage2D emissionImage;
layout(scalar, set = 0, binding = kBindDeferredMean) buffer Mean { vec4 means[]; };
layout(scalar, set = 0, binding = kBindDeferredM2) buffer M2 { vec4 m2s[]; };
layout(set = 0, binding = kBindDeferredMaterials) uniform usamplerBuffer materialTexels;
// Storage buffers, not uniform buffers: lavapipe compiles a shader variant with the values of
// the uniform buffers that decide its branches inlined, and keeps each (see path_trace.comp).
layout(scalar, set = 0, binding = kBindDeferredScene) readonly buffer Scene { SceneUniforms scene; };
layout(set = 0, binding = kBindDeferredLights) uniform usamplerBuffer lightTexels;
layout(set = 0, binding = kBindDeferredIrradiance) uniform samplerBuffer irradianceTexels;
layout(set = 0, binding = kBindDeferredPrefiltered) uniform samplerCube prefilteredEnvironment;
layout(set = 0, binding = kBindDeferredDfg) uniform samplerBuffer dfgTexels;
layout(set = 0, binding = kBindDeferredSkybox) uniform samplerCube skybox;
layout(scalar, set = 0, binding = kBindDeferredTiles) readonly buffer Tiles { uint tiles[]; };
layout(scalar, push_constant) uniform Push { DeferredParams params; };
layout(set = 0, binding = kBindDeferredMeanTexels) uniform samplerBuffer meanTexels; // `means`, read
layout(set = 0, binding = kBindDeferredM2Texels) uniform samplerBuffer m2Texels;     // `m2s`, read
#include "lib/accumulate.glsl"
#include "lib/shading.glsl"

// A colour that tells neighbouring ids apart.
vec3 idColor(uint id) {
    uint h = id * 0x9E3779B1u;
    h ^= h >> 15;
    h *= 0x85EBCA77u;
    h ^= h >> 13;
    return vec3(uvec3(h, h >> 8, h >> 16) & 255u) / 255.0;
}

// One pixel's G-buffer as shading sees it.
struct Surface {
    float distance; // from the eye along the view ray
    vec3 n;         // shading normal
    uint material;
    vec3 baseColor;
    float metallic;
    float roughness;
    vec3 emission;
};

Surface loadSurface(uvec4 s, vec4 albedo, vec4 emission) {
    return Surface(uintBitsToFloat(s.x), octDecode(uintBitsToFloat(s.yz)), s.w, albedo.rgb, albedo.a, emission.a,
                   emission.rgb);
}

// The material's KHR_materials_specular colour (xyz) and factor (w): texel 3 of its 16
// (shared/scene_gpu.h).
vec4 specularOf(uint material) {
    return uintBitsToFloat(texelFetch(materialTexels, int(material * kMaterialTexels + 3u)));
}

// The G-buffer channel kView shows, at a pixel that hit something.
vec3 channel(ivec2 p, Surface s) {
    if (kView == kViewDepth) return vec3(s.distance / (s.distance + params.focusDistance));
    if (kView == kViewShadingNormal) return s.n * 0.5 + 0.5;
    if (kView == kViewBaseColor) return s.baseColor;
    if (kView == kViewMetallic) return vec3(max(s.metallic, 0.0));
    if (kView == kViewRoughness) return vec3(s.roughness);
    if (kView == kViewSpecular) {
        vec4 f = specularOf(s.material);
        return f.rgb * f.w;
    }
    if (kView == kViewEmission) return s.emission;
    if (kView == kViewMaterialId) return idColor(s.material);
    uvec4 hit = imageLoad(hitImage, p);
    if (kView == kViewGeometricNormal) return octDecode(unpackSnorm2x16(hit.w)) * 0.5 + 0.5;
    if (kView == kViewTriangleId) return idColor(hit.x);
    vec2 b = uintBitsToFloat(hit.yz); // kViewBarycentrics
    return vec3(1.0 - b.x - b.y, b.x, b.y);
}

// The shaded radiance toward the eye from a pixel that hit something; `toEye` is the unit
// direction back along its view ray.
vec3 shaded(Surface g, vec3 toEye) {
    vec3 position = params.eye - toEye * g.distance;
    vec4 specular = specularOf(g.material);
    BrdfSurface s = BrdfSurface(g.baseColor, g.metallic, specular.rgb, g.roughness, specular.w, kBrdfModel, 0.0);
    if (kEnergyCompensation) s.energyBoost = energyBoostAt(kBrdfModel, g.roughness, dot(g.n, toEye));
    if (g.metallic == kGBufferDiffuseOnly) s = lambertOf(s); // the switch strategy
    vec3 around = kEnvironmentLit != 0u ? shadeEnvironment(s, g.n, toEye) : shadeAmbient(s, g.n, toEye);
    return shadePunctual(kLightCount, kLightKinds, s, position, g.n, toEye) + around + g.emission;
}

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (kTiles != kDeferredTilesAll) { // this workgroup's tile of the list
        uint tile = tiles[(kTiles - 1u) * deferredTileCount(params.size) + gl_WorkGroupID.x];
        p = ivec2(tile & 0xFFFFu, tile >> 16u) * int(kDeferredTile) + ivec2(gl_LocalInvocationID.xy);
    }
    if (any(greaterThanEqual(uvec2(p), params.size))) return;
    // The view ray: geometry moved by +jitter, so this pixel centre sees the scene at ndc - jitter.
    vec2 ndc = (vec2(p) + 0.5) * params.invSize * 2.0 - 1.0 - params.jitterNdc;
    vec4 far = params.worldFromClip * vec4(ndc, 1.0, 1.0);
    vec3 dir = normalize(far.xyz / far.w);
    // A sky tile has no hit and a surface tile nothing else: the list says, with no load.
    uvec4 surface = kTiles == kDeferredTilesSky ? uvec4(kGBufferNoHit) : imageLoad(surfaceImage, p);
    bool noHit = kTiles == kDeferredTilesSky || (kTiles != kDeferredTilesSurface && surface.w == kGBufferNoHit);
    vec3 radiance;
    if (noHit) {
        radiance = kView == kViewShaded && kSkybox ? textureLod(skybox, dir, 0.0).rgb : vec3(0.0); // nothing there
    } else {
        Surface s = loadSurface(surface, uintBitsToFloat(imageLoad(albedoImage, p)),
                                uintBitsToFloat(imageLoad(emissionImage, p)));
        radiance = kView == kViewShaded ? shaded(s, -dir) : channel(p, s);
    }
    const uint pixel = uint(p.y) * params.size.x + uint(p.x);
    if (kFirstSample) accumulateFirst(pixel, vec4(radiance, 1.0));
    else accumulateSample(pixel, params.sampleIndex, vec4(radiance, 1.0));
}
