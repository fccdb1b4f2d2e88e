// G-buffer pass, vertex stage. The draw is not indexed: vertex k of the draw is corner k % 3
// of triangle k / 3 (the world triangle order the BVH numbers), pulled through the index
// and vertex texel buffers (lib/vertices.glsl). Each corner gets its own barycentric pair, so the fragment
// stage receives the rasteriser's perspective-correct barycentrics of the triangle it hit,
// and the triangle's id from its provoking (first) vertex. This sample's sub-pixel jitter
// is applied in clip space.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/raster.h"
#include "shared/scene_gpu.h"

layout(set = 0, binding = kBindRasterVertices) uniform usamplerBuffer vertexTexels;
layout(set = 0, binding = kBindRasterIndices) uniform usamplerBuffer indexTexels;
#include "lib/vertices.glsl"
layout(scalar, push_constant) uniform Push { RasterParams params; };

layout(location = 0) out vec3 outWorldPos;
layout(location = 1) out vec3 outNormal;
layout(location = 2) flat out uvec2 outIds; // triangle, material
layout(location = 3) out vec4 outUv;        // uv0 in xy, uv1 in zw
layout(location = 4) out vec4 outColor;
layout(location = 5) out vec4 outTangent; // world xyz, w = handedness
layout(location = 6) out vec2 outBarycentrics;

void main() {
    uint corner = uint(gl_VertexIndex) % 3u;
    VertexGpu v = vertexAt(indexAt(uint(gl_VertexIndex)));
    vec4 clip = params.clipFromWorld * vec4(v.position, 1.0);
    clip.xy += params.jitterNdc * clip.w;
    gl_Position = clip;
    outWorldPos = v.position;
    outNormal = v.normal;
    outIds = uvec2(uint(gl_VertexIndex) / 3u, v.material);
    outUv = vec4(v.uv0, v.uv1);
    outColor = v.color;
    outTangent = v.tangent;
    outBarycentrics = vec2(corner == 1u ? 1.0 : 0.0, corner == 2u ? 1.0 : 0.0);
}
