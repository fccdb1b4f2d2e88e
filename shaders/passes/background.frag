// Background pass: the environment's radiance toward this pixel's (jittered) view direction.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/environment_gpu.h"

layout(scalar, set = 0, binding = kBindEnvironment) uniform Environment { EnvironmentGpu environment; };
layout(set = 0, binding = kBindEnvironmentMap) uniform sampler2D environmentMap;
layout(scalar, push_constant) uniform Push { BackgroundParams params; };
layout(location = 0) out vec4 outRadiance;

#include "lib/environment.glsl"

void main() {
    // Geometry moved by +jitter, so this pixel centre sees the scene at ndc - jitter.
    vec2 ndc = gl_FragCoord.xy * params.invSize * 2.0 - 1.0 - params.jitterNdc;
    vec4 far = params.worldFromClip * vec4(ndc, 1.0, 1.0);
    outRadiance = vec4(environmentRadiance(far.xyz / far.w), 1.0);
}
