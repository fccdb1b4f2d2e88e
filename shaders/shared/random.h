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

// The 32 bits in reverse order: GLSL's bitfieldReverse on the device (one intrinsic for the
// driver to lower as it does best), the same swaps of halves, bytes, nibbles, pairs and bits
// on the CPU.
#ifdef __cplusplus
PENUMBRA_FN uint reverseBits(uint x) {
    x = ((x >> 1u) & 0x55555555u) | ((x & 0x55555555u) << 1u);
    x = ((x >> 2u) & 0x33333333u) | ((x & 0x33333333u) << 2u);
    x = ((x >> 4u) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4u);
    x = ((x >> 8u) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8u);
    return (x >> 16u) | (x << 16u);
}
#else
uint reverseBits(uint x) {
    return bitfieldReverse(x);
}
#endif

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

// Sobol dimensions 0..3 of point `index` (primitive polynomials 1, x + 1, x^2 + x + 1,
// x^3 + x + 1 with Joe and Kuo's initial numbers 1; 1, 3; 1, 3, 1): the XOR of the direction
// numbers v_k of the index's set bits k. In straight-line code, not a loop over the index's
// bits: lavapipe runs a loop as many times as its slowest lane needs, and a scrambled index
// has bit 31 set half the time, so the loop ran 32 times for every lane. Dimension 0's v_k is
// bit 31 - k alone: the index reversed. Dimension 1's (the recurrence v_{k+1} = v_k ^ v_k >> 1,
// rows of Pascal's triangle mod 2) has bit 31 - j set where j's bits are a subset of k's
// (Lucas' theorem), so reversed, its bit j is the XOR of the index's bits at supersets of j:
// five shift-mask-XOR steps (sobolSupersets). Dimensions 2 and 3 take each bit's numbers from
// the table below, the recurrences' values (tests/unit/random_test.cpp rebuilds them).
PENUMBRA_FN uint sobolSupersets(uint v) {
    v ^= (v >> 1u) & 0x55555555u;
    v ^= (v >> 2u) & 0x33333333u;
    v ^= (v >> 4u) & 0x0F0F0F0Fu;
    v ^= (v >> 8u) & 0x00FF00FFu;
    return v ^ ((v >> 16u) & 0x0000FFFFu);
}

// Bit k of the index adds dimension 2's v_k (c2) and dimension 3's (c3).
#define PENUMBRA_SOBOL_COLUMN(k, c2, c3)                                                                               \
    {                                                                                                                  \
        uint set = 0u - ((index >> k) & 1u);                                                                           \
        x2 ^= c2 & set;                                                                                                \
        x3 ^= c3 & set;                                                                                                \
    }

PENUMBRA_FN uvec4 sobol4(uint index) {
    uint x2 = 0u, x3 = 0u;
    PENUMBRA_SOBOL_COLUMN(0, 0x80000000u, 0x80000000u)
    PENUMBRA_SOBOL_COLUMN(1, 0xC0000000u, 0xC0000000u)
    PENUMBRA_SOBOL_COLUMN(2, 0x60000000u, 0x20000000u)
    PENUMBRA_SOBOL_COLUMN(3, 0x90000000u, 0x50000000u)
    PENUMBRA_SOBOL_COLUMN(4, 0xE8000000u, 0xF8000000u)
    PENUMBRA_SOBOL_COLUMN(5, 0x5C000000u, 0x74000000u)
    PENUMBRA_SOBOL_COLUMN(6, 0x8E000000u, 0xA2000000u)
    PENUMBRA_SOBOL_COLUMN(7, 0xC5000000u, 0x93000000u)
    PENUMBRA_SOBOL_COLUMN(8, 0x68800000u, 0xD8800000u)
    PENUMBRA_SOBOL_COLUMN(9, 0x9CC00000u, 0x25400000u)
    PENUMBRA_SOBOL_COLUMN(10, 0xEE600000u, 0x59E00000u)
    PENUMBRA_SOBOL_COLUMN(11, 0x55900000u, 0xE6D00000u)
    PENUMBRA_SOBOL_COLUMN(12, 0x80680000u, 0x78080000u)
    PENUMBRA_SOBOL_COLUMN(13, 0xC09C0000u, 0xB40C0000u)
    PENUMBRA_SOBOL_COLUMN(14, 0x60EE0000u, 0x82020000u)
    PENUMBRA_SOBOL_COLUMN(15, 0x90550000u, 0xC3050000u)
    PENUMBRA_SOBOL_COLUMN(16, 0xE8808000u, 0x208F8000u)
    PENUMBRA_SOBOL_COLUMN(17, 0x5CC0C000u, 0x51474000u)
    PENUMBRA_SOBOL_COLUMN(18, 0x8E606000u, 0xFBEA2000u)
    PENUMBRA_SOBOL_COLUMN(19, 0xC5909000u, 0x75D93000u)
    PENUMBRA_SOBOL_COLUMN(20, 0x6868E800u, 0xA0858800u)
    PENUMBRA_SOBOL_COLUMN(21, 0x9C9C5C00u, 0x914E5400u)
    PENUMBRA_SOBOL_COLUMN(22, 0xEEEE8E00u, 0xDBE79E00u)
    PENUMBRA_SOBOL_COLUMN(23, 0x5555C500u, 0x25DB6D00u)
    PENUMBRA_SOBOL_COLUMN(24, 0x8000E880u, 0x58800080u)
    PENUMBRA_SOBOL_COLUMN(25, 0xC0005CC0u, 0xE54000C0u)
    PENUMBRA_SOBOL_COLUMN(26, 0x60008E60u, 0x79E00020u)
    PENUMBRA_SOBOL_COLUMN(27, 0x9000C590u, 0xB6D00050u)
    PENUMBRA_SOBOL_COLUMN(28, 0xE8006868u, 0x800800F8u)
    PENUMBRA_SOBOL_COLUMN(29, 0x5C009C9Cu, 0xC00C0074u)
    PENUMBRA_SOBOL_COLUMN(30, 0x8E00EEEEu, 0x200200A2u)
    PENUMBRA_SOBOL_COLUMN(31, 0xC5005555u, 0x50050093u)
    return uvec4(reverseBits(index), reverseBits(sobolSupersets(index)), x2, x3);
}
#undef PENUMBRA_SOBOL_COLUMN

// Owen-scrambled Sobol (Burley 2020, "Practical Hash-based Owen Scrambling"): the same
// signature as random4, but the samples of one pixel and dimension group are the first
// points of a 4D Sobol sequence (Joe and Kuo's first four dimensions) whose index and each
// coordinate are nested-uniform scrambled by hashes of (seed, pixel, group). Every sample is
// uniform (unbiased) and every power-of-two prefix of a pixel's samples is stratified in
// each group's four dimensions; the index shuffle keeps the groups independent.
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
