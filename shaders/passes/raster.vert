// Raster pass, vertex stage: pulls vertices from the storage buffer and applies this
// sample's sub-pixel jitter in clip space.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/raster.h"
#include "shared/scene_gpu.h"

layout(scalar, set = 0, binding = kBindRasterVertices) readonly buffer Vertices { VertexGpu vertices[]; };
layout(scalar, push_constant) uniform Push { RasterParams params; };

layout(location = 0) out vec3 outWorldPos;
layout(location = 1) out vec3 outNormal;
layout(location = 2) flat out uint outMaterial;
layout(location = 3) out vec4 outUv; // uv0 in xy, uv1 in zw
layout(location = 4) out vec4 outColor;
layout(location = 5) out vec4 outTangent; // world xyz, w = handedness

void main() {
    VertexGpu v = vertices[gl_VertexIndex];
    vec4 clip = params.clipFromWorld * vec4(v.position, 1.0);
    clip.xy += params.jitterNdc * clip.w;
    gl_Position = clip;
    outWorldPos = v.position;
    outNormal = v.normal;
    outMaterial = v.material;
    outUv = vec4(v.uv0, v.uv1);
    outColor = v.color;
    outTangent = v.tangent;
}
