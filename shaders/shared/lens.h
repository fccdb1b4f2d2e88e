// The thin-lens camera (docs/techniques.md, section 2): primary rays start at a uniform point on the
// aperture and pass through the pixel's point on the focal plane, a true plane at the focus
// distance along the view axis. The aperture is a disc (concentric mapping, Shirley and
// Chiu 1997) or a regular n-gon (one of its n triangles picked uniformly, then a uniform
// point in it), so out-of-focus highlights take its shape. With aperture radius 0 every
// lens point is the camera's position and the ray is exactly the pinhole's. Shared by the
// path tracer and the CPU tests.
#ifndef PENUMBRA_SHARED_LENS_H
#define PENUMBRA_SHARED_LENS_H
#include "shared/compat.h"

// (No `const` on locals: in GLSL that means a compile-time constant.)
PENUMBRA_GPU_BEGIN

const float kLensPi = 3.14159265358979f;

// A camera's frame and lens as ray generation needs them. 80 bytes.
struct LensCameraGpu {
    vec3 position;        // the lens centre (world)
    float apertureRadius; // metres; 0 is a pinhole
    vec3 right;           // unit, world
    float focusDistance;  // metres along `forward` to the focal plane
    vec3 up;              // unit, world, perpendicular to right and forward
    float tanHalfFovY;    // tan(vertical field of view / 2)
    vec3 forward;         // unit, world: the view axis
    float aspect;         // width / height
    uint blades;          // 0: a disc; n >= 3: a regular n-gon
    float bladeRotation;  // radians: the n-gon's first corner, counter-clockwise from `right`
    uint pad0;
    uint pad1;
};
PENUMBRA_GPU_SIZE(LensCameraGpu, 80);

// A uniform point on the unit disc from u in [0,1)^2, the concentric mapping: squares of
// [-1,1]^2 map to rings, so strata stay compact and area is preserved.
PENUMBRA_FN vec2 concentricDisc(vec2 u) {
    vec2 p = u * 2.0f - vec2(1.0f);
    if (p.x == 0.0f && p.y == 0.0f) return vec2(0.0f);
    float r, phi;
    if (abs(p.x) > abs(p.y)) {
        r = p.x;
        phi = (kLensPi / 4.0f) * (p.y / p.x);
    } else {
        r = p.y;
        phi = (kLensPi / 2.0f) - (kLensPi / 4.0f) * (p.x / p.y);
    }
    return r * vec2(cos(phi), sin(phi));
}

// A uniform point in the regular n-gon inscribed in the unit circle, first corner at angle
// `rotation`: u.x picks one of the n triangles (centre, corner k, corner k + 1) and is reused
// for the point inside it, u.y the other coordinate. n >= 3.
PENUMBRA_FN vec2 regularPolygon(vec2 u, uint n, float rotation) {
    float scaled = u.x * float(n);
    float k = min(floor(scaled), float(n) - 1.0f);
    float s = scaled - k; // uniform in [0, 1) again
    float a0 = rotation + 2.0f * kLensPi * k / float(n);
    float a1 = rotation + 2.0f * kLensPi * (k + 1.0f) / float(n);
    vec2 c0 = vec2(cos(a0), sin(a0)), c1 = vec2(cos(a1), sin(a1));
    // Uniform in the triangle (0, c0, c1): sqrt(s) is the distance fraction from the centre.
    float r = sqrt(s);
    return r * ((1.0f - u.y) * c0 + u.y * c1);
}

// A uniform point on the aperture, in units of its radius (the unit disc or n-gon).
PENUMBRA_FN vec2 aperturePoint(LensCameraGpu cam, vec2 u) {
    return cam.blades >= 3u ? regularPolygon(u, cam.blades, cam.bladeRotation) : concentricDisc(u);
}

// The point on the focal plane that the image point `ndc` (x right, y down, in [-1, 1]^2
// across the image) shows, relative to the camera's position.
PENUMBRA_FN vec3 focalOffset(LensCameraGpu cam, vec2 ndc) {
    vec3 d = cam.forward + (ndc.x * cam.tanHalfFovY * cam.aspect) * cam.right - (ndc.y * cam.tanHalfFovY) * cam.up;
    return cam.focusDistance * d;
}

// The primary ray for image point `ndc` through lens sample `u`: origin on the aperture,
// unit direction toward the focal point. Both are formed relative to the camera's position,
// so nothing cancels against a large world coordinate; with apertureRadius 0 the lens
// offset is exactly 0, the origin is the position and the direction the pinhole's, for
// every u.
PENUMBRA_FN void lensRay(LensCameraGpu cam, vec2 ndc, vec2 u, PENUMBRA_OUT(vec3) origin, PENUMBRA_OUT(vec3) direction) {
    vec2 a = aperturePoint(cam, u) * cam.apertureRadius;
    vec3 lens = a.x * cam.right + a.y * cam.up;
    origin = cam.position + lens;
    direction = normalize(focalOffset(cam, ndc) - lens);
}

PENUMBRA_GPU_END
#endif
