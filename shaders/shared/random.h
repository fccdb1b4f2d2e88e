// The path tracer's random numbers: a pure function of (seed, pixel, sample, dimension
// group), so the same seed gives the same image to the bit, on any device and in any
// dispatch order, with no state to carry. pcg4d (Jarzynski and Olano 2020, "Hash Functions
// for GPU Rendering") turns the four integers into four well-mixed 32-bit words; each
// dimension group gives four uniform numbers in [0, 1) with 24 bits. Integer arithmetic
// only, so GLSL and C++ agree exactly.
#ifndef PENUMBRA_SHARED_RANDOM_H
#define PENUMBRA_SHARED_RANDOM_H
#include "shared/compat.h"

// (No `const` on locals: in GLSL that means a compile-time constant.)
PENUMBRA_GPU_BEGIN

PENUMBRA_FN uvec4 pcg4d(uvec4 v) {
    v = v * 1664525u + uvec4(1013904223u);
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    v = v ^ (v >> 16u);
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    return v;
}

// Uniform in [0, 1): the top 24 bits, exactly representable as a float.
PENUMBRA_FN float unitFloat(uint bits) {
    return float(bits >> 8u) * (1.0f / 16777216.0f);
}

// Four uniform numbers for dimensions 4 group .. 4 group + 3 of sample `sampleIndex` of
// `pixel`. `seed` is the settings' 64-bit seed folded to 32 bits (foldSeed).
PENUMBRA_FN vec4 random4(uint seed, uvec2 pixel, uint sampleIndex, uint group) {
    uvec4 h = pcg4d(uvec4(pixel.x, pixel.y, sampleIndex, seed ^ (group * 0x9E3779B9u)));
    return vec4(unitFloat(h.x), unitFloat(h.y), unitFloat(h.z), unitFloat(h.w));
}

// Owen-scrambled Sobol (Burley 2020, "Practical Hash-based Owen Scrambling"): the same
// signature as random4, but the samples of one pixel and dimension group are the first
// points of a 4D Sobol sequence (Joe and Kuo's first four dimensions) whose index and each
// coordinate are nested-uniform scrambled by hashes of (seed, pixel, group). Every sample is
// uniform (unbiased) and every power-of-two prefix of a pixel's samples is stratified in
// each group's four dimensions; the index shuffle keeps the groups independent.
PENUMBRA_FN uint reverseBits(uint x) {
    x = ((x >> 1u) & 0x55555555u) | ((x & 0x55555555u) << 1u);
    x = ((x >> 2u) & 0x33333333u) | ((x & 0x33333333u) << 2u);
    x = ((x >> 4u) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4u);
    x = ((x >> 8u) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8u);
    return (x >> 16u) | (x << 16u);
}

// Laine and Karras's hash, as Burley refines it: a random permutation of the bits' binary
// tree when applied to the reversed bits (each bit flipped by a hash of the bits above it).
PENUMBRA_FN uint nestedUniformScramble(uint x, uint seed) {
    x = reverseBits(x);
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return reverseBits(x);
}

// Sobol dimensions 0..3 of point `index`: the direction numbers made by their recurrences as
// the index's bits are read (primitive polynomials 1, x + 1, x^2 + x + 1, x^3 + x + 1 with
// Joe and Kuo's initial numbers 1; 1, 3; 1, 3, 1).
PENUMBRA_FN uvec4 sobol4(uint index) {
    uvec4 x = uvec4(0u);
    uint v0 = 0x80000000u, v1 = 0x80000000u;
    uint v2a = 0x80000000u, v2b = 0xC0000000u;                    // v(k), v(k + 1) of dimension 2
    uint v3a = 0x80000000u, v3b = 0xC0000000u, v3c = 0x20000000u; // v(k), v(k + 1), v(k + 2) of dimension 3
    for (uint k = 0u; index != 0u; ++k) {
        if ((index & 1u) != 0u) x = x ^ uvec4(v0, v1, v2a, v3a);
        index >>= 1u;
        v0 >>= 1u;
        v1 ^= v1 >> 1u;
        uint n2 = v2a ^ (v2a >> 2u) ^ v2b;
        v2a = v2b;
        v2b = n2;
        uint n3 = v3a ^ (v3a >> 3u) ^ v3b;
        v3a = v3b;
        v3b = v3c;
        v3c = n3;
    }
    return x;
}

PENUMBRA_FN vec4 sobol4Owen(uint seed, uvec2 pixel, uint sampleIndex, uint group) {
    uvec4 h = pcg4d(uvec4(pixel.x, pixel.y, group, seed ^ 0x5bd1e995u));
    uvec4 x = sobol4(nestedUniformScramble(sampleIndex, h.x));
    uvec4 g = pcg4d(h);
    x = uvec4(nestedUniformScramble(x.x, g.x), nestedUniformScramble(x.y, g.y), nestedUniformScramble(x.z, g.z),
              nestedUniformScramble(x.w, g.w));
    return vec4(unitFloat(x.x), unitFloat(x.y), unitFloat(x.z), unitFloat(x.w));
}

PENUMBRA_GPU_END

#ifdef __cplusplus
namespace penumbra::gpu {
// The settings' seed as random4 takes it.
inline uint foldSeed(uint64_t seed) {
    return uint(seed) ^ uint(seed >> 32);
}
} // namespace penumbra::gpu
#endif

#endif
