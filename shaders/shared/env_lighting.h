// Environment lighting in raster quality (the fast approximate answer to set against the
// path tracer's): diffuse irradiance from 9 spherical-harmonic coefficients of the
// environment (Ramamoorthi, Hanrahan 2001), and specular radiance from a cube whose mip k
// is the environment convolved with the GGX lobe of roughness k / (levels - 1), seen along
// the mirror direction with N = V = R (Karis 2013, the "split sum"), scaled by the lobe's
// directional albedo. Shared by the prefilter pass, the raster shading and the CPU tests.
#ifndef PENUMBRA_SHARED_ENV_LIGHTING_H
#define PENUMBRA_SHARED_ENV_LIGHTING_H
#include "shared/compat.h"

// (No `const` on locals: in GLSL that means a compile-time constant.)
PENUMBRA_GPU_BEGIN

const uint kPrefilterFaceSize = 128; // level 0 of the prefiltered cube; 8 levels down to 1 texel
const uint kPrefilterSamples = 64;   // GGX samples per texel (levels above 0)
// The split sum's second factor: the directional albedo of the specular lobe, F0 a + b,
// tabulated over N.V and roughness for each BRDF model (precompute/dfg_table.cpp integrates it
// from shared/brdf.h): kDfgSize x kDfgSize vec2 (a, b) per model, N.V fastest.
const uint kDfgSize = 32;
const uint kBindPrefilterSource = 0; // combined image sampler: the lighting cube with its mips
const uint kBindPrefilterTarget = 1; // storage image: one level of the prefiltered cube

// Push constants of the prefilter pass. 16 bytes.
struct PrefilterParams {
    uint size;          // this level's face size, texels
    float roughness;    // of the GGX lobe this level holds
    float sourceTexels; // face size of the source cube's level 0
    uint sourceLevels;
};
PENUMBRA_GPU_SIZE(PrefilterParams, 16);

// Irradiance coefficients: E(n) = sum c_i y_i(n), the cosine lobe's convolution folded in.
// 9 x 16 bytes (rgb in xyz).
struct IrradianceGpu {
    vec4 c[9];
};
PENUMBRA_GPU_SIZE(IrradianceGpu, 144);

// The first 9 real spherical harmonics at unit direction n.
PENUMBRA_FN float shBasis(uint i, vec3 n) {
    if (i == 0u) return 0.282095f;
    if (i == 1u) return 0.488603f * n.y;
    if (i == 2u) return 0.488603f * n.z;
    if (i == 3u) return 0.488603f * n.x;
    if (i == 4u) return 1.092548f * n.x * n.y;
    if (i == 5u) return 1.092548f * n.y * n.z;
    if (i == 6u) return 0.315392f * (3.0f * n.z * n.z - 1.0f);
    if (i == 7u) return 1.092548f * n.x * n.z;
    return 0.546274f * (n.x * n.x - n.y * n.y);
}

// The cosine lobe's convolution weight of band l (pi, 2 pi / 3, pi / 4).
PENUMBRA_FN float shCosineBand(uint i) {
    return i == 0u ? 3.141593f : (i < 4u ? 2.094395f : 0.785398f);
}

PENUMBRA_FN vec3 irradiance(IrradianceGpu e, vec3 n) {
    vec3 sum = vec3(0.0f);
    for (uint i = 0u; i < 9u; ++i)
        sum += vec3(e.c[i]) * shBasis(i, n);
    return max(sum, vec3(0.0f)); // 9 terms can ring below zero behind a bright light
}

// Sample i of n on the Hammersley point set.
PENUMBRA_FN vec2 hammersley(uint i, uint n) {
    uint b = i;
    b = (b << 16u) | (b >> 16u);
    b = ((b & 0x55555555u) << 1u) | ((b & 0xAAAAAAAAu) >> 1u);
    b = ((b & 0x33333333u) << 2u) | ((b & 0xCCCCCCCCu) >> 2u);
    b = ((b & 0x0F0F0F0Fu) << 4u) | ((b & 0xF0F0F0F0u) >> 4u);
    b = ((b & 0x00FF00FFu) << 8u) | ((b & 0xFF00FF00u) >> 8u);
    return vec2(float(i) / float(n), float(b) * 2.3283064365386963e-10f);
}

// A GGX-distributed half vector for uniform u in [0, 1)^2, in the frame whose z is the
// normal: cos^2 theta = (1 - u.x) / (1 + (alpha^2 - 1) u.x), phi = 2 pi u.y. xyz is the
// unit half vector, w its sin theta (so w^2 is |N x H|^2 for ggxD).
PENUMBRA_FN vec4 ggxHalfVector(vec2 u, float alpha) {
    float a2 = alpha * alpha;
    float cos2 = (1.0f - u.x) / (1.0f + (a2 - 1.0f) * u.x);
    float cosH = sqrt(cos2);
    float sinH = sqrt(max(1.0f - cos2, 0.0f));
    float phi = 6.283185307f * u.y;
    return vec4(sinH * cos(phi), sinH * sin(phi), cosH, sinH);
}

// Index of entry (model, roughness index, N.V index) in the table.
PENUMBRA_FN uint dfgIndex(uint model, uint r, uint c) {
    return (model * kDfgSize + r) * kDfgSize + c;
}

// Where (model, roughness, N.V) falls in the table for a bilinear read: the entries of the
// cell's four corners and the weights toward N.V's and roughness's next entries. The shaders
// (lib/dfg.glsl) and the CPU (precompute/dfg_table.cpp) read the table through it. `modelCount`
// clamps the model (kBrdfModelCount; this header does not know the models).
struct DfgCell {
    uvec4 entries; // (r, c), (r, c + 1), (r + 1, c), (r + 1, c + 1)
    vec2 weights;  // along N.V, along roughness
};

PENUMBRA_FN DfgCell dfgCell(uint model, uint modelCount, float roughness, float nv) {
    float n1 = float(kDfgSize - 1u);
    vec2 p = vec2(clamp(nv, 0.0f, 1.0f), clamp(roughness, 0.0f, 1.0f)) * n1;
    uvec2 i = min(uvec2(p), uvec2(kDfgSize - 2u));
    uint m = min(model, modelCount - 1u);
    DfgCell cell;
    cell.entries = uvec4(dfgIndex(m, i.y, i.x), dfgIndex(m, i.y, i.x + 1u), dfgIndex(m, i.y + 1u, i.x),
                         dfgIndex(m, i.y + 1u, i.x + 1u));
    cell.weights = p - vec2(i);
    return cell;
}

PENUMBRA_GPU_END
#endif
