// Deferred pass: each pixel's shading from the G-buffer (shared/gbuffer.h) under the punctual
// lights, the light from all around (the prefiltered environment or the hemispherical
// ambient) and its emission (lib/shading.glsl), the skybox where nothing was hit, or one
// G-buffer channel (kView); then folds it into the running mean and M2.
// The view, the BRDF model and whether the environment lights the scene are specialisation
// constants: lavapipe runs both sides of every branch, so each combination is its own
// pipeline with only its own code.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/brdf.h"
#include "shared/deferred.h"
#include "shared/gbuffer.h"
#include "shared/scene_gpu.h"
#include "shared/env_lighting.h"

layout(constant_id = 0) const uint kView = kViewShaded;
layout(constant_id = 1) const uint kBrdfModel = kBrdfGgx;
layout(constant_id = 2) const uint kEnvironmentLit = 0u;

layout(local_size_x = kDeferredTile, local_size_y = kDeferredTile) in;
layout(set = 0, binding = kBindDeferredGBuffer + kGBufferHit, rgba32ui) uniform readonly uimage2D hitImage;
layout(set = 0, binding = kBindDeferredGBuffer + kGBufferPosition, rgba32f) uniform readonly image2D positionImage;
layout(set = 0, binding = kBindDeferredGBuffer + kGBufferNormals, rgba32f) uniform readonly image2D normalsImage;
layout(set = 0, binding = kBindDeferredGBuffer + kGBufferBaseColor, rgba32f) uniform readonly image2D baseColorImage;
layout(set = 0, binding = kBindDeferredGBuffer + kGBufferSpecular, rgba32f) uniform readonly image2D specularImage;
layout(set = 0, binding = kBindDeferredGBuffer + kGBufferEmission, rgba32f) uniform readonly image2D emissionImage;
layout(scalar, set = 0, binding = kBindDeferredMean) buffer Mean { vec4 means[]; };
layout(scalar, set = 0, binding = kBindDeferredM2) buffer M2 { vec4 m2s[]; };
layout(scalar, set = 0, binding = kBindDeferredScene) uniform Scene { SceneUniforms scene; };
layout(scalar, set = 0, binding = kBindDeferredLights) readonly buffer Lights { LightGpu lights[]; };
layout(scalar, set = 0, binding = kBindDeferredIrradiance) uniform Irradiance { IrradianceGpu irradianceSh; };
layout(set = 0, binding = kBindDeferredPrefiltered) uniform samplerCube prefilteredEnvironment;
layout(scalar, set = 0, binding = kBindDeferredDfg) readonly buffer Dfg { vec2 dfgTable[]; };
layout(set = 0, binding = kBindDeferredSkybox) uniform samplerCube skybox;
layout(scalar, push_constant) uniform Push { DeferredParams params; };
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

// The G-buffer channel kView shows, at a pixel that hit something.
vec3 channel(ivec2 p, uvec4 hit) {
    if (kView == kViewDepth) {
        float d = imageLoad(positionImage, p).w;
        return vec3(d / (d + params.focusDistance));
    }
    if (kView == kViewShadingNormal) return octDecode(imageLoad(normalsImage, p).xy) * 0.5 + 0.5;
    if (kView == kViewGeometricNormal) return octDecode(imageLoad(normalsImage, p).zw) * 0.5 + 0.5;
    if (kView == kViewBaseColor) return imageLoad(baseColorImage, p).rgb;
    if (kView == kViewMetallic) return vec3(imageLoad(baseColorImage, p).a);
    if (kView == kViewRoughness) return vec3(imageLoad(emissionImage, p).a);
    if (kView == kViewSpecular) {
        vec4 s = imageLoad(specularImage, p);
        return s.rgb * s.a;
    }
    if (kView == kViewEmission) return imageLoad(emissionImage, p).rgb;
    if (kView == kViewMaterialId) return idColor(hit.w);
    if (kView == kViewTriangleId) return idColor(hit.x);
    vec2 b = uintBitsToFloat(hit.yz); // kViewBarycentrics
    return vec3(1.0 - b.x - b.y, b.x, b.y);
}

// The shaded radiance at a pixel that hit something.
vec3 shaded(ivec2 p) {
    vec3 position = imageLoad(positionImage, p).xyz;
    vec4 base = imageLoad(baseColorImage, p);
    vec4 specular = imageLoad(specularImage, p);
    vec4 emission = imageLoad(emissionImage, p);
    vec3 n = octDecode(imageLoad(normalsImage, p).xy);
    vec3 v = normalize(params.eye - position);
    BrdfSurface s = BrdfSurface(base.rgb, base.a, specular.rgb, emission.a, specular.a, kBrdfModel);
    vec3 around = kEnvironmentLit != 0u ? shadeEnvironment(s, n, v) : shadeAmbient(s, n, v);
    return shadePunctual(s, position, n, v) + around + emission.rgb;
}

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(uvec2(p), params.size))) return;
    uvec4 hit = imageLoad(hitImage, p);
    vec3 radiance;
    if (hit.x == kGBufferNoHit) {
        if (kView == kViewShaded) {
            // Geometry moved by +jitter, so this pixel centre sees the scene at ndc - jitter.
            vec2 ndc = (vec2(p) + 0.5) * params.invSize * 2.0 - 1.0 - params.jitterNdc;
            vec4 far = params.worldFromClip * vec4(ndc, 1.0, 1.0);
            radiance = textureLod(skybox, far.xyz / far.w, 0.0).rgb;
        } else {
            radiance = vec3(0.0); // nothing there
        }
    } else {
        radiance = kView == kViewShaded ? shaded(p) : channel(p, hit);
    }
    accumulateSample(uint(p.y) * params.size.x + uint(p.x), params.sampleIndex, vec4(radiance, 1.0));
}
