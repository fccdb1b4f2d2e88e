// The tessellated sphere's triangle weights and alias table (see env_sphere.h).
#include "precompute/env_sphere.h"

#include "precompute/alias_table.h"
#include "precompute/env_distribution.h"
#include "shared/env_sampling.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace penumbra::precompute {

namespace {

using RadianceLookup = std::function<glm::vec3(glm::vec3 direction)>;

struct TriangleIntegral {
    double luminance = 0.0; // mean over the solid angle, negatives and non-finite as 0
    glm::dvec3 radiance{0.0};
};

// Means over the solid angle of flat triangle (a, b, c): the points are the centroids of a
// kEnvSphereStrata^2 grid of equal-area sub-triangles (uniform in area), each weighted by the
// area-to-solid-angle Jacobian cos / |x|^2 = h / |x|^3.
TriangleIntegral integrateTriangle(glm::dvec3 a, glm::dvec3 b, glm::dvec3 c, const RadianceLookup& radiance) {
    const glm::dvec3 e1 = b - a, e2 = c - a;
    const double h = std::fabs(glm::dot(glm::normalize(glm::cross(e1, e2)), a));
    const double m = kEnvSphereStrata;
    TriangleIntegral out;
    double jacobianSum = 0.0;
    for (uint32_t i = 0; i < kEnvSphereStrata; ++i)
        for (uint32_t j = 0; i + j < kEnvSphereStrata; ++j)
            for (uint32_t down = 0; down < (i + j + 1 < kEnvSphereStrata ? 2u : 1u); ++down) {
                const double offset = down ? 2.0 / 3.0 : 1.0 / 3.0;
                const glm::dvec3 x = a + ((i + offset) / m) * e1 + ((j + offset) / m) * e2;
                const double r = glm::length(x), jacobian = h / (r * r * r);
                const glm::vec3 rgb = radiance(glm::vec3(x / r));
                const double luminance = 0.2126 * rgb.r + 0.7152 * rgb.g + 0.0722 * rgb.b;
                if (std::isfinite(luminance)) {
                    out.luminance += jacobian * std::max(luminance, 0.0);
                    out.radiance += jacobian * glm::dvec3(rgb);
                }
                jacobianSum += jacobian;
            }
    out.luminance /= jacobianSum;
    out.radiance /= jacobianSum;
    return out;
}

EnvironmentSphere buildSphere(uint32_t n, const RadianceLookup& radiance) {
    EnvironmentSphere s;
    s.subdivisions = n;
    const uint32_t count = gpu::envSphereTriangleCount(n);
    std::vector<double> weight(count), solidAngle(count);
    s.averageRadiance.resize(count);
    double total = 0.0;
    for (uint32_t t = 0; t < count; ++t) {
        glm::vec3 a, b, c;
        gpu::envSphereTriangle(t, n, a, b, c);
        const TriangleIntegral mean = integrateTriangle(a, b, c, radiance);
        solidAngle[t] = sphericalTriangleSolidAngle(a, b, c);
        weight[t] = mean.luminance * solidAngle[t];
        s.averageRadiance[t] = glm::vec3(mean.radiance);
        total += weight[t];
    }
    s.table = buildAliasTable(total > 0.0 ? weight : solidAngle); // nothing bright: uniform
    realiseAliasPdfs(s.table); // P(triangle) as 24-bit uniforms pick it, not just as weighted
    return s;
}

} // namespace

double sphericalTriangleSolidAngle(glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
    const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    const double numerator = std::fabs(glm::dot(a, glm::cross(b, c)));
    const double denominator = la * lb * lc + glm::dot(a, b) * lc + glm::dot(b, c) * la + glm::dot(c, a) * lb;
    return 2.0 * std::atan2(numerator, denominator);
}

EnvironmentSphere buildEnvironmentSphere(const ImageF& map, uint32_t subdivisions) {
    return buildSphere(subdivisions, [&map](glm::vec3 d) {
        float sinTheta = 0.0f;
        const uint32_t texel = gpu::envTexelOf(d, map.width, map.height, sinTheta); // the nearest texel
        const float* p = &map.pixels[size_t(texel) * 4];
        return glm::vec3(p[0], p[1], p[2]);
    });
}

EnvironmentSphere buildLightingSphere(const Environment& env, uint32_t subdivisions) {
    if (env.kind == EnvironmentKind::None) return {};
    if (env.kind == EnvironmentKind::LatLong && env.map)
        return buildEnvironmentSphere(boxAveragedLightingMap(*env.map), subdivisions);
    Environment unrotated = env;
    unrotated.rotationDegrees = 0.0f;
    return buildSphere(subdivisions, [&unrotated](glm::vec3 d) { return environmentRadiance(unrotated, d); });
}

glm::vec3 EnvironmentSphere::sample(glm::vec3 u, float& pdfOut) const {
    const uint32_t tri = sampleAlias(table, u.x);
    glm::vec3 a, b, c;
    gpu::envSphereTriangle(tri, subdivisions, a, b, c);
    const glm::vec3 d = glm::normalize(gpu::envSpherePoint(a, b, c, {u.y, u.z}));
    pdfOut = gpu::envSpherePdf(table[tri].pdf, a, b, c, d);
    return d;
}

float EnvironmentSphere::pdf(glm::vec3 d) const {
    const uint32_t tri = gpu::envSphereLocate(d, subdivisions);
    glm::vec3 a, b, c;
    gpu::envSphereTriangle(tri, subdivisions, a, b, c);
    return gpu::envSpherePdf(table[tri].pdf, a, b, c, d);
}

} // namespace penumbra::precompute
