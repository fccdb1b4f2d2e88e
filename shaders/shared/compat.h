// Lets one header define GPU structs and constants for GLSL and for C++ (GLM).
// GLSL side: scalar block layout (GL_EXT_scalar_block_layout), so a vec3 takes 12 bytes
// and aligns to 4, exactly like glm::vec3. C++ side: everything lives in penumbra::gpu.
// Rules for shared structs: no bool, size_t or pointers; explicit padding; a
// PENUMBRA_GPU_SIZE check beside each struct (tests also compare member offsets with
// the SPIR-V reflection of the compiled shaders).
// Shared functions: mark them PENUMBRA_FN (inline in C++, nothing in GLSL), output parameters
// PENUMBRA_OUT(T) (T& in C++, out T in GLSL), write float
// literals with an f suffix (GLM has no float-double mixed operators), and keep to
// functions both languages have with the same meaning (atan(y, x), acos, clamp, mix, ...).
// PENUMBRA_PRECISE marks values that
// must be computed exactly as written (GLSL `precise`: no fused multiply-add); a function
// body that relies on it starts with PENUMBRA_NO_CONTRACT for the C++ compilers that fuse.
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
#define PENUMBRA_OUT(T) T&
#define PENUMBRA_PRECISE
// GCC in ISO mode (-std=c++20, as here) never contracts a * b + c into an FMA; clang must be told.
#if defined(__clang__)
#define PENUMBRA_NO_CONTRACT _Pragma("clang fp contract(off)")
#else
#define PENUMBRA_NO_CONTRACT
#endif
#define PENUMBRA_GPU_SIZE(T, bytes)                                                                                    \
    static_assert(sizeof(T) == (bytes), #T " must be " #bytes " bytes, as in GLSL scalar layout");                     \
    static_assert(std::is_standard_layout_v<T> && std::is_trivially_copyable_v<T>, #T " must be plain data")
// For structs a shader assembles from texels (no block layout to reflect): the byte offset
// the shader's texel and component index stand for.
#define PENUMBRA_GPU_OFFSET(T, member, bytes)                                                                          \
    static_assert(offsetof(T, member) == (bytes), #T "::" #member " must be at byte " #bytes)
#else
#extension GL_EXT_scalar_block_layout : require
#define PENUMBRA_GPU_BEGIN
#define PENUMBRA_GPU_END
#define PENUMBRA_GPU_SIZE(T, bytes)
#define PENUMBRA_GPU_OFFSET(T, member, bytes)
#define PENUMBRA_FN
#define PENUMBRA_OUT(T) out T
#define PENUMBRA_PRECISE precise
#define PENUMBRA_NO_CONTRACT
#endif

#endif
