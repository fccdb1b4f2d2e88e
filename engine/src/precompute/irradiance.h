// The irradiance of an environment as nine spherical-harmonic coefficients (SH9, Ramamoorthi
// and Hanrahan 2001; docs/techniques.md section 5.11), projected from a small cube read back.
#pragma once

#include <cstdint>

#include "shared/env_lighting.h"

namespace penumbra::precompute {

// A cube level read back as rgba floats, face-major (6 faces of size x size): each texel
// weighted by its solid angle, convolved with the clamped cosine.
gpu::IrradianceGpu irradianceFromCube(const float* texels, uint32_t size);

} // namespace penumbra::precompute
