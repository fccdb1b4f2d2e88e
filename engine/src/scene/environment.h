// Environment internals shared by the loader, the CPU reference and (later) the GPU upload:
// the sky's precomputed GPU parameters, bilinear lat-long lookups, the non-finite sweep.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "penumbra/environment.h"
#include "shared/sky.h"

namespace penumbra {

// The sun's edge fades over this fraction of its radius, centred on the radius: the disc's
// weight is 1/2 at sunRadiusDegrees.
constexpr float kSunEdgeFraction = 0.1f;

// SkyGpu from a valid description: unit toSun, squared chords of the disc edge, radiance
// from irradiance (sunIrradiance * sunColor = sunRadiance * pi (c_in^2 + c_out^2) / 2).
gpu::SkyGpu makeSkyGpu(const SkyDescription& sky);

// Bilinear lookup at image coordinates (s, t) (shaders/shared/latlong.h): wraps across the
// seam in s, clamps at the poles in t. Returns .rgb.
glm::vec3 sampleLatLong(const ImageF& map, glm::vec2 st);

// Replaces every texel with a NaN or +-Inf channel by black, sets alpha to 1, and returns
// how many texels it replaced.
uint64_t replaceNonFiniteTexels(ImageF& map);

} // namespace penumbra
