// Encode pass: exposure (given, or metered by the exposure pass), tone mapping, then the
// selected display encoding into an 8-bit target. The encoding and the tone map are
// specialisation constants, so each pipeline holds only its own curve.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/encode.h"
#include "shared/exposure.h"
#include "shared/spec_constants.h"
#include "lib/color.glsl"
#include "shared/tonemap.h"

layout(set = 0, binding = kBindEncodeRadiance) uniform samplerBuffer radianceTexels;
layout(scalar, set = 0, binding = kBindEncodeCounters) readonly buffer Counters { uvec4 counters[]; }; // PathCountersGpu
layout(scalar, set = 0, binding = kBindEncodeExposure) readonly buffer Exposure { ExposureGpu exposure; };
layout(scalar, push_constant) uniform Push { EncodeParams params; };
layout(constant_id = kSpecEncodeMode) const uint kMode = kEncodeSrgbFramebuffer; // with its flags
layout(constant_id = kSpecEncodeTonemap) const uint kTonemap = kTonemapNone;
layout(location = 0) out vec4 outColor;

// 0 black, then blue, cyan, yellow, red at 1 (and beyond).
vec3 heat(float t) {
    const vec3 stops[5] = vec3[](vec3(0.0), vec3(0.1, 0.2, 1.0), vec3(0.0, 0.9, 0.9), vec3(1.0, 0.9, 0.1),
                                 vec3(1.0, 0.1, 0.05));
    float x = clamp(t, 0.0, 1.0) * 4.0;
    uint i = min(uint(x), 3u);
    return mix(stops[i], stops[i + 1u], x - float(i));
}

void main() {
    uvec2 p = uvec2(gl_FragCoord.xy);
    uint pixel = p.y * params.width + p.x;
    const uint mode = kMode & 15u;
    float scale = (kMode & kEncodeAutoExposure) != 0u ? exposure.scale : params.exposureScale;
    vec3 c = (kMode & kEncodeSourcePathLength) != 0u
                 ? heat(float(counters[pixel].z) * scale) // .z: interactions
                 : tonemap(kTonemap, texelFetch(radianceTexels, int(pixel)).rgb * scale);
    if (mode == kEncodeSrgbExact) c = encodeSrgbExact(c);
    else if (mode == kEncodePow22) c = encodePow22(c);
    else if (mode == kEncodeLinearOnSrgb) c = decodeSrgbExact(c);
    // Otherwise the _SRGB attachment (or nothing, for linear) encodes on write.
    outColor = vec4(c, 1.0);
}
