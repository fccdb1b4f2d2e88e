// One level of the prefiltered environment cube: for each texel direction N, the lighting
// cube convolved with the GGX lobe of this level's roughness around N (V = R = N), by
// kPrefilterSamples GGX-distributed half vectors, weighted by N.L, each read from the
// source mip whose texels match the sample's solid angle (Krivanek, Colbert 2008), which
// keeps 64 samples free of fireflies.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/brdf.h"
#include "shared/cubemap.h"
#include "shared/env_lighting.h"

layout(local_size_x = kEnvCubeGroupSize, local_size_y = kEnvCubeGroupSize) in;
layout(set = 0, binding = kBindPrefilterSource) uniform samplerCube source;
layout(set = 0, binding = kBindPrefilterTarget, rgba32f) writeonly uniform image2DArray target;
layout(scalar, push_constant) uniform Push { PrefilterParams params; };

void main() {
    uvec3 id = gl_GlobalInvocationID;
    if (id.x >= params.size || id.y >= params.size) return;
    vec3 n = normalize(cubeDirection(id.z, (vec2(id.xy) + 0.5) / float(params.size)));
    if (params.roughness <= 0.0) {
        imageStore(target, ivec3(id), vec4(textureLod(source, n, 0.0).rgb, 1.0));
        return;
    }
    vec3 up = abs(n.z) < 0.999 ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0);
    vec3 tx = normalize(cross(up, n));
    vec3 ty = cross(n, tx);
    float alpha = brdfAlpha(params.roughness);
    float texelSolidAngle = 4.0 * kBrdfPi / (6.0 * params.sourceTexels * params.sourceTexels);
    vec3 sum = vec3(0.0);
    float weight = 0.0;
    for (uint i = 0u; i < kPrefilterSamples; ++i) {
        vec2 u = hammersley(i, kPrefilterSamples);
        vec4 local = ggxHalfVector(u, alpha);
        float cosH = local.z, sinH = local.w;
        vec3 h = tx * local.x + ty * local.y + n * cosH;
        vec3 l = 2.0 * dot(n, h) * h - n;
        float nl = dot(n, l);
        if (nl <= 0.0) continue;
        // pdf of l: D(h) (N.H) / (4 V.H), with V = N: D / 4.
        float pdf = ggxD(cosH, sinH * sinH, alpha) * 0.25;
        float sampleSolidAngle = 1.0 / (float(kPrefilterSamples) * max(pdf, 1e-8));
        float lod = clamp(0.5 * log2(sampleSolidAngle / texelSolidAngle) + 1.0, 0.0, float(params.sourceLevels - 1u));
        sum += textureLod(source, l, lod).rgb * nl;
        weight += nl;
    }
    imageStore(target, ivec3(id), vec4(weight > 0.0 ? sum / weight : vec3(0.0), 1.0));
}
