// Small, fast, seedable randomness for host-side choices (e.g. per-sample jitter).
// SplitMix64 (Steele, Lea, Flood 2014): good statistical quality from a 64-bit counter.
#pragma once

#include <cstdint>

namespace penumbra {

inline uint64_t splitMix64(uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

// Uniform in [0, 1) with 24 bits, exactly representable as float.
inline float uniformFloat(uint64_t bits) {
    return float(bits >> 40) * (1.0f / 16777216.0f);
}

} // namespace penumbra
