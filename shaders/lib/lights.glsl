// The punctual lights (KHR_lights_punctual, glTF units and falloff) as the shaders read them:
// LightGpu from its texels and what arrives from it at a point. The including shader
// declares `lightTexels` (a usamplerBuffer over LightGpu[]).
#ifndef PENUMBRA_LIB_LIGHTS_GLSL
#define PENUMBRA_LIB_LIGHTS_GLSL
#include "shared/scene_gpu.h"

// The distance lightIncident reports for a directional light.
const float kLightInfinitelyFar = 3.4e38;

// Light k from its four texels (the offsets in shared/scene_gpu.h).
LightGpu loadLight(uint k) {
    int t = int(k * kLightTexels);
    uvec4 a = texelFetch(lightTexels, t), b = texelFetch(lightTexels, t + 1);
    uvec4 c = texelFetch(lightTexels, t + 2), d = texelFetch(lightTexels, t + 3);
    return LightGpu(uintBitsToFloat(a.xyz), a.w, uintBitsToFloat(b.xyz), uintBitsToFloat(b.w), uintBitsToFloat(c.xyz),
                    uintBitsToFloat(c.w), uintBitsToFloat(d.x), 0u, 0u, 0u);
}

// Radiance-to-irradiance factor of `light` at p, the direction toward it and its distance:
// what arrives on a surface facing the light, per unit of the light's intensity.
//   point, spot: 1 / d^2, windowed to 0 at `range` by glTF's (1 - (d / range)^4)^2;
//   spot: times t^2, t = clamp(cos x spotScale + spotOffset, 0, 1);
//   directional: 1 (intensity is lux), kLightInfinitelyFar away.
// `kinds` (kLightKinds*: a constant where the caller knows which kinds the scene has) leaves
// out the code of the kinds that cannot occur; lavapipe would run it for every lane.
vec3 lightIncidentOf(uint kinds, LightGpu light, vec3 p, out vec3 toLight, out float distance) {
    const uint directional = 1u << kLightDirectional;
    if ((kinds & directional) != 0u && (kinds == directional || light.type == kLightDirectional)) {
        toLight = -light.direction;
        distance = kLightInfinitelyFar;
        return light.intensity;
    }
    vec3 d = light.position - p;
    float dist2 = max(dot(d, d), 1e-8);
    toLight = d * inversesqrt(dist2);
    distance = sqrt(dist2);
    float falloff = 1.0 / dist2;
    if (light.range > 0.0) {
        float r = dist2 / (light.range * light.range);
        float w = clamp(1.0 - r * r, 0.0, 1.0);
        falloff *= w * w;
    }
    if ((kinds & (1u << kLightSpot)) != 0u && light.type == kLightSpot) {
        float t = clamp(dot(-toLight, light.direction) * light.spotScale + light.spotOffset, 0.0, 1.0);
        falloff *= t * t;
    }
    return light.intensity * falloff;
}

vec3 lightIncident(LightGpu light, vec3 p, out vec3 toLight, out float distance) {
    return lightIncidentOf(kLightKindsAll, light, p, toLight, distance);
}

#endif
