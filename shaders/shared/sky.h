// The procedural sky: a horizon-to-zenith gradient, a ground colour below the horizon and
// a sun disc. Analytic and cheap, so the GPU (skybox, path tracer) and the CPU tests
// evaluate the same function. Radiance in linear RGB; directions world space, unit length.
#ifndef PENUMBRA_SHARED_SKY_H
#define PENUMBRA_SHARED_SKY_H
#include "shared/compat.h"

PENUMBRA_GPU_BEGIN

// The model, for a unit direction d with y = d.y (the sine of the elevation):
//   sky(y)    = mix(horizon, zenith, 1 - (1 - y)^3)              for y >= 0
//   a(y)      = smoothstep(-horizonBlend, horizonBlend, y)       0 below, 1 above the horizon
//   L(d)      = mix(ground, sky(max(y, 0)), a) + a * sunRadiance * disc(d)
//   disc(d)   = 1 - smoothstep(sunChord2Inner, sunChord2Outer, |d - toSun|^2)
// |d - toSun| is the chord between d and the sun direction; a cap of chord c covers the solid
// angle pi c^2 exactly, so the disc's integral over the sphere is
// pi (sunChord2Inner + sunChord2Outer) / 2 (smoothstep is point-symmetric about its middle),
// which the host uses to turn the sun's irradiance into sunRadiance. The ground hides the sun
// below the horizon (the factor a). Everything is continuous: the horizon and the disc's
// edge are blended, not cut, so nothing aliases and nothing jumps.
// 80 bytes.
struct SkyGpu {
    vec3 zenith;          // radiance straight up
    float sunChord2Inner; // squared chord where the disc starts to fade (< sunChord2Outer)
    vec3 horizon;         // radiance just above the horizon
    float sunChord2Outer; // squared chord where the disc has faded to 0
    vec3 ground;          // radiance below the horizon
    float horizonBlend;   // half-width of the horizon blend, in y = sin(elevation); > 0
    vec3 toSun;           // unit direction toward the sun
    float pad0;
    vec3 sunRadiance; // radiance inside the disc
    float pad1;
};
PENUMBRA_GPU_SIZE(SkyGpu, 80);

const float kSkyGradientExponent = 3.0f; // 1 - (1 - y)^3: mostly zenith colour above ~30 degrees

PENUMBRA_FN float skyAboveHorizonWeight(SkyGpu sky, float y) {
    return smoothstep(-sky.horizonBlend, sky.horizonBlend, y);
}

PENUMBRA_FN vec3 skyRadiance(SkyGpu sky, vec3 d) {
    float y = clamp(d.y, -1.0f, 1.0f);
    float gradient = 1.0f - pow(1.0f - max(y, 0.0f), kSkyGradientExponent);
    vec3 skyColor = mix(sky.horizon, sky.zenith, gradient);
    float above = skyAboveHorizonWeight(sky, y);
    vec3 toSunChord = d - sky.toSun;
    float disc = 1.0f - smoothstep(sky.sunChord2Inner, sky.sunChord2Outer, dot(toSunChord, toSunChord));
    return mix(sky.ground, skyColor, above) + (above * disc) * sky.sunRadiance;
}

PENUMBRA_GPU_END
#endif
