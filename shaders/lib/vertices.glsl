// The scene's vertices and indices, read as texel buffers: the including shader declares
// `vertexTexels` (usamplerBuffer, R32G32B32A32_UINT over VertexGpu[], kVertexTexels texels a
// vertex) and `indexTexels` (usamplerBuffer, R32_UINT over the indices, 3 per triangle in
// world triangle order). lavapipe fetches a texel at per-lane addresses for a few
// instructions where a storage-buffer load costs tens (docs/techniques.md 5.12); the fetches
// of members a caller does not use are removed by the compiler.
#ifndef PENUMBRA_LIB_VERTICES_GLSL
#define PENUMBRA_LIB_VERTICES_GLSL
#include "shared/scene_gpu.h"

VertexGpu vertexAt(uint i) {
    int t = int(i * kVertexTexels);
    uvec4 a = texelFetch(vertexTexels, t), b = texelFetch(vertexTexels, t + 1), c = texelFetch(vertexTexels, t + 2);
    uvec4 d = texelFetch(vertexTexels, t + 3), e = texelFetch(vertexTexels, t + 4);
    return VertexGpu(uintBitsToFloat(a.xyz), uintBitsToFloat(uvec3(a.w, b.xy)), uintBitsToFloat(uvec4(b.zw, c.xy)),
                     uintBitsToFloat(c.zw), uintBitsToFloat(d.xy), uintBitsToFloat(uvec4(d.zw, e.xy)), e.z, e.w);
}

// The material of a vertex alone (one fetch).
uint vertexMaterialAt(uint i) { return texelFetch(vertexTexels, int(i * kVertexTexels + 4u)).z; }

uint indexAt(uint k) { return texelFetch(indexTexels, int(k)).x; }

#endif
