// Direction <-> lat-long (equirectangular) map coordinates, the lecture's convention
// (docs/techniques.md, section 3.1), and rotation about +y. Compiles as GLSL and as C++ (GLM),
// so the CPU tests check the code the GPU runs. World space: right-handed, +y up. README.md
// "Environment maps" documents this.
#ifndef PENUMBRA_SHARED_LATLONG_H
#define PENUMBRA_SHARED_LATLONG_H
#include "shared/compat.h"

PENUMBRA_GPU_BEGIN

const float kPi = 3.14159265358979f;

// The lecture's mapping: u in [0,2] (azimuth), v in [0,1] (polar angle from +y).
//   theta = pi (u - 1), phi = pi v,  D = (sin(phi) sin(theta), cos(phi), -sin(phi) cos(theta))
// u = 1 looks toward -z, u = 1.5 toward +x, u = 0.5 toward -x, u = 0 and u = 2 toward +z.
PENUMBRA_FN vec3 latLongDirectionFromUv(vec2 uv) {
    float theta = kPi * (uv.x - 1.0f);
    float phi = kPi * uv.y;
    float sinPhi = sin(phi);
    return vec3(sinPhi * sin(theta), cos(phi), -sinPhi * cos(theta));
}

// Inverse: u = 1 + atan2(d.x, -d.z) / pi, v = acos(d.y) / pi, for any non-zero d.
// Returns u in [0,2) (the seam value 2 is wrapped to 0) and v in [0,1].
PENUMBRA_FN vec2 latLongUvFromDirection(vec3 d) {
    float horizontal = sqrt(d.x * d.x + d.z * d.z);
    // On the poles (x = z = 0) every u is the same direction, and GLSL leaves atan(0, 0)
    // undefined (GLM and C return 0 or +-pi by the zeros' signs): pick u = 1 there.
    float u = horizontal == 0.0f ? 1.0f : 1.0f + atan(d.x, -d.z) / kPi;
    u = u >= 2.0f ? u - 2.0f : u; // atan gives +pi (u = 2) toward +z; the image wraps there
    // acos(d.y) computed as atan(|d.xz|, d.y): the same angle for unit d, but acos loses
    // half its digits near the poles (in float ~3e-4 rad at d.y = 1); this keeps ~1e-7.
    float v = atan(horizontal, d.y) / kPi;
    return vec2(u, v);
}

// Image coordinates: s = u / 2 in [0,1) across the width (left to right), t = v in [0,1]
// down the height (row 0 is the top, +y). Texel (i, j) of a W x H map has its centre at
// s = (i + 0.5) / W, t = (j + 0.5) / H. The image centre looks toward -z, three quarters
// across toward +x.
PENUMBRA_FN vec2 latLongImageFromDirection(vec3 d) {
    vec2 uv = latLongUvFromDirection(d);
    return vec2(0.5f * uv.x, uv.y);
}

PENUMBRA_FN vec3 latLongDirectionFromImage(vec2 st) {
    return latLongDirectionFromUv(vec2(2.0f * st.x, st.y));
}

// Rotation about +y by the angle a whose cosine and sine are given: counter-clockwise seen
// from above (+y looking down), the right-hand rule; a = 90 degrees takes -z to -x.
PENUMBRA_FN vec3 rotateAboutY(vec3 d, float cosA, float sinA) {
    return vec3(cosA * d.x + sinA * d.z, d.y, cosA * d.z - sinA * d.x);
}

PENUMBRA_GPU_END
#endif
