// F4: four floats with the few operations the BVH builder's binning needs. SSE2 where the
// compiler has it, plain loops otherwise; lane for lane the same IEEE operations either
// way, so a tree does not depend on which one was compiled.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace penumbra::accel {

#if defined(__SSE2__)
struct F4 {
    __m128 v;
    static F4 load(const float* p) { return {_mm_load_ps(p)}; } // 16-byte aligned
    static F4 set(float x, float y, float z) { return {_mm_set_ps(0.0f, z, y, x)}; }
    friend F4 operator+(F4 a, F4 b) { return {_mm_add_ps(a.v, b.v)}; }
    friend F4 operator-(F4 a, F4 b) { return {_mm_sub_ps(a.v, b.v)}; }
    friend F4 operator*(F4 a, F4 b) { return {_mm_mul_ps(a.v, b.v)}; }
    friend F4 min(F4 a, F4 b) { return {_mm_min_ps(a.v, b.v)}; }
    friend F4 max(F4 a, F4 b) { return {_mm_max_ps(a.v, b.v)}; }
    void truncate(int32_t out[4]) const { _mm_storeu_si128(reinterpret_cast<__m128i*>(out), _mm_cvttps_epi32(v)); }
    glm::vec3 xyz() const {
        alignas(16) float f[4];
        _mm_store_ps(f, v);
        return {f[0], f[1], f[2]};
    }
};
#else
struct F4 {
    float v[4];
    static F4 load(const float* p) { return {{p[0], p[1], p[2], p[3]}}; }
    static F4 set(float x, float y, float z) { return {{x, y, z, 0.0f}}; }
    template <typename Op> static F4 map(F4 a, F4 b, Op op) {
        return {{op(a.v[0], b.v[0]), op(a.v[1], b.v[1]), op(a.v[2], b.v[2]), op(a.v[3], b.v[3])}};
    }
    friend F4 operator+(F4 a, F4 b) {
        return map(a, b, [](float x, float y) { return x + y; });
    }
    friend F4 operator-(F4 a, F4 b) {
        return map(a, b, [](float x, float y) { return x - y; });
    }
    friend F4 operator*(F4 a, F4 b) {
        return map(a, b, [](float x, float y) { return x * y; });
    }
    friend F4 min(F4 a, F4 b) {
        return map(a, b, [](float x, float y) { return y < x ? y : x; });
    }
    friend F4 max(F4 a, F4 b) {
        return map(a, b, [](float x, float y) { return y > x ? y : x; });
    }
    void truncate(int32_t out[4]) const {
        for (int i = 0; i < 4; ++i)
            out[i] = int32_t(v[i]);
    }
    glm::vec3 xyz() const { return {v[0], v[1], v[2]}; }
};
#endif

} // namespace penumbra::accel
