// SH9 irradiance from a cube (irradiance.h).
#include "precompute/irradiance.h"

#include <cmath>

#include <glm/glm.hpp>

#include "shared/cubemap.h"

namespace penumbra::precompute {

gpu::IrradianceGpu irradianceFromCube(const float* texels, uint32_t size) {
    glm::dvec3 coeff[9] = {};
    for (uint32_t f = 0; f < 6; ++f)
        for (uint32_t y = 0; y < size; ++y)
            for (uint32_t x = 0; x < size; ++x) {
                const glm::vec2 st((float(x) + 0.5f) / float(size), (float(y) + 0.5f) / float(size));
                const glm::vec3 d = gpu::cubeDirection(f, st);
                // Solid angle of the texel: its area on the unit cube face over |d|^3.
                const double len2 = double(glm::dot(d, d));
                const double solidAngle = 4.0 / (double(size) * size) / (len2 * std::sqrt(len2));
                const glm::vec3 n = glm::normalize(d);
                const float* p = texels + ((size_t(f) * size + y) * size + x) * 4;
                const glm::dvec3 radiance(p[0], p[1], p[2]);
                for (uint32_t i = 0; i < 9; ++i)
                    coeff[i] += radiance * double(gpu::shBasis(i, n)) * solidAngle;
            }
    gpu::IrradianceGpu out{};
    for (uint32_t i = 0; i < 9; ++i)
        out.c[i] = glm::vec4(glm::vec3(coeff[i] * double(gpu::shCosineBand(i))), 0.0f);
    return out;
}

} // namespace penumbra::precompute
