// Build-time check that the shared environment headers compile as GLSL (glslang plus the
// SPIR-V validator), and the module whose reflection tests SkyGpu's member offsets. Not run:
// drawing the environment on the GPU is later work; its passes will run these functions.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/latlong.h"
#include "shared/sky.h"

layout(local_size_x = 8) in;
layout(scalar, set = 0, binding = 0) readonly buffer Sky { SkyGpu sky; };
layout(scalar, set = 0, binding = 1) buffer Directions { vec4 values[]; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    vec3 d = normalize(values[i].xyz);
    vec2 st = latLongImageFromDirection(rotateAboutY(d, 0.0f, 1.0f));
    vec3 back = latLongDirectionFromImage(st);
    values[i] = vec4(skyRadiance(sky, back), st.x + st.y);
}
