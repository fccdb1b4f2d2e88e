// Lets one header define GPU structs and constants for GLSL and for C++ (GLM).
// GLSL side: scalar block layout (GL_EXT_scalar_block_layout), so a vec3 takes 12 bytes
// and aligns to 4, exactly like glm::vec3. C++ side: everything lives in penumbra::gpu.
// Rules for shared structs: no bool, size_t or pointers; explicit padding; a
// PENUMBRA_GPU_SIZE check beside each struct (tests also compare member offsets with
// the SPIR-V reflection of the compiled shaders).
// Shared functions: mark them PENUMBRA_FN (inline in C++, nothing in GLSL), write float
// literals with an f suffix (GLM has no float-double mixed operators), and keep to
// functions both languages have with the same meaning (atan(y, x), acos, clamp, mix, ...).
#ifndef PENUMBRA_SHARED_COMPAT_H
#define PENUMBRA_SHARED_COMPAT_H

#ifdef __cplusplus
#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#include <type_traits>
#define PENUMBRA_GPU_BEGIN                                                                                             \
    namespace penumbra::gpu {                                                                                          \
    using namespace glm;                                                                                               \
    using uint = std::uint32_t;
#define PENUMBRA_GPU_END }
#define PENUMBRA_FN inline
#define PENUMBRA_GPU_SIZE(T, bytes)                                                                                    \
    static_assert(sizeof(T) == (bytes), #T " must be " #bytes " bytes, as in GLSL scalar layout");                     \
    static_assert(std::is_standard_layout_v<T> && std::is_trivially_copyable_v<T>, #T " must be plain data")
#else
#extension GL_EXT_scalar_block_layout : require
#define PENUMBRA_GPU_BEGIN
#define PENUMBRA_GPU_END
#define PENUMBRA_GPU_SIZE(T, bytes)
#define PENUMBRA_FN
#endif

#endif
