// Background pass (the skybox): the environment cube's radiance toward this pixel's
// (jittered) view direction, at its finest level.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/environment_gpu.h"

layout(set = 0, binding = kBindBackgroundCube) uniform samplerCube environmentCube;
layout(scalar, push_constant) uniform Push { BackgroundParams params; };
layout(location = 0) out vec4 outRadiance;

void main() {
    // Geometry moved by +jitter, so this pixel centre sees the scene at ndc - jitter.
    vec2 ndc = gl_FragCoord.xy * params.invSize * 2.0 - 1.0 - params.jitterNdc;
    vec4 far = params.worldFromClip * vec4(ndc, 1.0, 1.0);
    outRadiance = vec4(textureLod(environmentCube, far.xyz / far.w, 0.0).rgb, 1.0);
}
