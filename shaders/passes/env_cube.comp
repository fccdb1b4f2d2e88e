// Environment to cube map, level 0: each texel the average of samples x samples directions
// through its footprint of the environment's radiance (lib/environment.glsl: the uniform
// colour, the sky or the lat-long map, with rotation and intensity). Supersampling keeps a
// lat-long map larger than the faces from aliasing.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/cubemap.h"
#include "shared/environment_gpu.h"

layout(local_size_x = kEnvCubeGroupSize, local_size_y = kEnvCubeGroupSize) in;
// Storage buffers, not uniform buffers: lavapipe compiles a shader variant with the values of
// the uniform buffers that decide its branches inlined, and keeps each (see path_trace.comp).
layout(scalar, set = 0, binding = kBindEnvironment) readonly buffer Environment { EnvironmentGpu environment; };
layout(set = 0, binding = kBindEnvironmentMap) uniform sampler2D environmentMap;
layout(set = 0, binding = kBindEnvCubeTarget, rgba32f) writeonly uniform image2DArray target;
layout(scalar, push_constant) uniform Push { EnvCubeParams params; };

#include "lib/environment.glsl"

void main() {
    uvec3 id = gl_GlobalInvocationID;
    if (id.x >= params.size || id.y >= params.size) return;
    vec3 sum = vec3(0.0);
    uint n = max(params.samples, 1u);
    for (uint j = 0u; j < n; ++j)
        for (uint i = 0u; i < n; ++i) {
            vec2 st = (vec2(id.xy) + (vec2(i, j) + 0.5) / float(n)) / float(params.size);
            sum += environmentRadiance(cubeDirection(id.z, st));
        }
    imageStore(target, ivec3(id), vec4(sum / float(n * n), 1.0));
}
