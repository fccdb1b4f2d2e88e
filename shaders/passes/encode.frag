// Encode pass: exposure, then the selected display encoding into an 8-bit target.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/encode.h"
#include "lib/color.glsl"

layout(set = 0, binding = kBindEncodeRadiance, rgba32f) uniform readonly image2D radianceImage;
layout(scalar, push_constant) uniform Push { EncodeParams params; };
layout(location = 0) out vec4 outColor;

void main() {
    vec3 c = imageLoad(radianceImage, ivec2(gl_FragCoord.xy)).rgb * params.exposureScale;
    if (params.mode == kEncodeSrgbExact) c = encodeSrgbExact(c);
    else if (params.mode == kEncodePow22) c = encodePow22(c);
    else c = clamp(c, 0.0, 1.0); // the _SRGB attachment (or nothing, for linear) encodes on write
    outColor = vec4(c, 1.0);
}
