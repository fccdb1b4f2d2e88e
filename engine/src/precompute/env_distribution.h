// The alias table that importance-samples a lat-long environment map by luminance x
// sin(polar angle) (shared/env_sampling.h has the sampling and the pdf), built on the CPU
// in double precision, and CPU sampling through the shared functions, for the tests and as
// the path tracer's reference.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "penumbra/environment.h"
#include "penumbra/image.h"
#include "shared/env_sampling.h"

namespace penumbra::precompute {

struct EnvironmentDistribution {
    uint32_t width = 0, height = 0;
    std::vector<gpu::AliasEntry> table; // width x height, row-major like the map

    // A map-space direction from u in [0, 1)^3 (u.x picks the texel, u.yz the point in it),
    // and its solid-angle pdf.
    glm::vec3 sample(glm::vec3 u, float& pdf) const;
    // The solid-angle pdf of sampling map-space direction d (unit).
    float pdf(glm::vec3 d) const;
};

// Texel weights are Rec. 709 luminance (negative values count as 0) times the sine of the
// texel row's polar angle. A map with no positive weight gives the sine weights alone
// (uniform over the sphere's area, texel by texel).
EnvironmentDistribution buildEnvironmentDistribution(const ImageF& map);

// The distribution that samples an environment as a light, in its map space (before its
// rotation): a lat-long map's own texels, box-averaged down to at most kMaxLightingWidth
// across (the pdf only steers samples; their radiance is the full map's); a sky or uniform
// colour evaluated at the texel centres of a kProceduralWidth x kProceduralWidth / 2 grid.
// Empty for no environment.
constexpr uint32_t kMaxLightingWidth = 1024, kProceduralWidth = 256;
EnvironmentDistribution buildLightingDistribution(const Environment& env);

// A lat-long map box-averaged by a power of two down to at most kMaxLightingWidth across (the
// map itself, copied, when it is that small already): what the lighting distributions steer by.
ImageF boxAveragedLightingMap(const ImageF& map);

} // namespace penumbra::precompute
