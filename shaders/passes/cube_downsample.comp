// One mip level of the environment cube from the level above: each texel the mean of the
// 2x2 texels it covers, on each face.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/cubemap.h"

layout(local_size_x = kEnvCubeGroupSize, local_size_y = kEnvCubeGroupSize) in;
layout(set = 0, binding = kBindEnvCubeSource, rgba32f) readonly uniform image2DArray source;
layout(set = 0, binding = kBindEnvCubeTarget, rgba32f) writeonly uniform image2DArray target;
layout(scalar, push_constant) uniform Push { EnvCubeParams params; };

void main() {
    uvec3 id = gl_GlobalInvocationID;
    if (id.x >= params.size || id.y >= params.size) return;
    ivec3 p = ivec3(2 * id.xy, id.z);
    vec4 sum = imageLoad(source, p) + imageLoad(source, p + ivec3(1, 0, 0)) + imageLoad(source, p + ivec3(0, 1, 0)) +
               imageLoad(source, p + ivec3(1, 1, 0));
    imageStore(target, ivec3(id), 0.25 * sum);
}
