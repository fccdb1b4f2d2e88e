// Encode pass: exposure, tone mapping, then the selected display encoding into an 8-bit target.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/encode.h"
#include "lib/color.glsl"
#include "shared/tonemap.h"

layout(scalar, set = 0, binding = kBindEncodeRadiance) readonly buffer Radiance { vec4 radiance[]; };
layout(scalar, push_constant) uniform Push { EncodeParams params; };
layout(location = 0) out vec4 outColor;

void main() {
    uvec2 p = uvec2(gl_FragCoord.xy);
    vec3 c = tonemap(params.tonemap, radiance[p.y * params.width + p.x].rgb * params.exposureScale);
    if (params.mode == kEncodeSrgbExact) c = encodeSrgbExact(c);
    else if (params.mode == kEncodePow22) c = encodePow22(c);
    else if (params.mode == kEncodeLinearOnSrgb) c = decodeSrgbExact(c);
    // Otherwise the _SRGB attachment (or nothing, for linear) encodes on write.
    outColor = vec4(c, 1.0);
}
