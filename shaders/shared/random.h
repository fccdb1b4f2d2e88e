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
