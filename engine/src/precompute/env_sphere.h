// The tessellated-sphere environment light (shaders/shared/env_sphere.h has the geometry, the
// sampling and the pdf): each of the 8 N^2 sphere-inscribed triangles gets a probability in
// proportion to the environment's luminance integrated over its solid angle, built in double
// precision, and CPU sampling through the shared functions, for the tests and as a reference.
// The triangles' average radiance is kept for reports only: shading reads the original map in
// the sampled direction, so the estimator stays unbiased.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "penumbra/environment.h"
#include "penumbra/image.h"
#include "shared/env_sphere.h"

namespace penumbra::precompute {

struct EnvironmentSphere {
    uint32_t subdivisions = 0;              // N: each octahedron face is an N x N triangle grid
    std::vector<gpu::AliasEntry> table;     // 8 N^2, by triangle index; pdf = P(triangle), realised
                                            // (precompute/alias_table.h realiseAliasPdfs)
    std::vector<glm::vec3> averageRadiance; // 8 N^2: mean linear RGB over each triangle's solid angle

    // A map-space direction from u in [0, 1)^3 (u.x picks the triangle, u.yz the point in it),
    // and its solid-angle pdf (from the sampled triangle).
    glm::vec3 sample(glm::vec3 u, float& pdf) const;
    // The solid-angle pdf of sampling map-space direction d (unit).
    float pdf(glm::vec3 d) const;
};

// N = 32: 8192 triangles of about 1.5e-3 sr (2.2 degrees across), small enough that the
// proposal follows a map's features at the scale of a 1024-wide lighting map's texel
// neighbourhoods, while the table stays at 128 KiB and one sphere builds in tens of ms.
constexpr uint32_t kEnvSphereSubdivisions = 32;
// Each triangle's luminance integral: the midpoints of a kEnvSphereStrata^2 sub-triangle grid
// (64 points, spaced like the texels of a 1024-wide map at N = 32).
constexpr uint32_t kEnvSphereStrata = 8;

// Triangle weights: the mean Rec. 709 luminance over the triangle's solid angle (the nearest
// texel at each stratum point, weighted by its area-to-solid-angle Jacobian; negative and
// non-finite texels count as 0) times its exact solid angle. A map with no positive weight
// gives the solid angles alone (uniform over the sphere).
EnvironmentSphere buildEnvironmentSphere(const ImageF& map, uint32_t subdivisions = kEnvSphereSubdivisions);

// The sphere that samples an environment as a light, in its map space (before its rotation),
// like buildLightingDistribution: a lat-long map box-averaged to at most kMaxLightingWidth
// across; a sky or uniform colour evaluated at the stratum directions. Empty for no
// environment.
EnvironmentSphere buildLightingSphere(const Environment& env, uint32_t subdivisions = kEnvSphereSubdivisions);

// The solid angle of the spherical triangle spanned by directions a, b, c (any length), by
// Van Oosterom and Strackee (1983): tan(omega / 2) = |a . (b x c)| / (|a||b||c| + (a . b)|c| +
// (b . c)|a| + (c . a)|b|).
double sphericalTriangleSolidAngle(glm::dvec3 a, glm::dvec3 b, glm::dvec3 c);

} // namespace penumbra::precompute
