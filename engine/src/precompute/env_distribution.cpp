// The environment's texel weights and its alias table (see env_distribution.h).
#include "precompute/env_distribution.h"

#include "precompute/alias_table.h"

#include <algorithm>
#include <cmath>

namespace penumbra::precompute {

EnvironmentDistribution buildEnvironmentDistribution(const ImageF& map) {
    EnvironmentDistribution d;
    d.width = map.width;
    d.height = map.height;
    std::vector<double> weight(map.pixelCount());
    double total = 0.0;
    for (uint32_t y = 0; y < map.height; ++y) {
        const double sinTheta = std::sin(M_PI * (y + 0.5) / map.height);
        for (uint32_t x = 0; x < map.width; ++x) {
            const float* p = map.at(x, y);
            const double luminance = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
            double& w = weight[size_t(y) * map.width + x];
            w = std::isfinite(luminance) ? std::max(luminance, 0.0) * sinTheta : 0.0;
            total += w;
        }
    }
    if (!(total > 0.0)) // nothing bright: the sine weights alone
        for (uint32_t y = 0; y < map.height; ++y)
            for (uint32_t x = 0; x < map.width; ++x)
                weight[size_t(y) * map.width + x] = std::sin(M_PI * (y + 0.5) / map.height);
    d.table = buildAliasTable(weight);
    realiseAliasPdfs(d.table); // the pdf the shaders divide by is what their uniforms pick
    return d;
}

ImageF boxAveragedLightingMap(const ImageF& map) {
    uint32_t factor = 1;
    while (map.width / factor > kMaxLightingWidth && map.height / (2 * factor) >= 1)
        factor *= 2;
    ImageF out(std::max(map.width / factor, 1u), std::max(map.height / factor, 1u));
    for (uint32_t y = 0; y < out.height; ++y)
        for (uint32_t x = 0; x < out.width; ++x) {
            float* texel = out.at(x, y);
            uint32_t n = 0;
            for (uint32_t j = y * factor; j < std::min((y + 1) * factor, map.height); ++j)
                for (uint32_t i = x * factor; i < std::min((x + 1) * factor, map.width); ++i, ++n)
                    for (int c = 0; c < 3; ++c)
                        texel[c] += map.at(i, j)[c];
            for (int c = 0; c < 3; ++c)
                texel[c] = n ? texel[c] / float(n) : 0.0f;
        }
    return out;
}

EnvironmentDistribution buildLightingDistribution(const Environment& env) {
    if (env.kind == EnvironmentKind::None) return {};
    ImageF importance;
    if (env.kind == EnvironmentKind::LatLong && env.map) {
        importance = boxAveragedLightingMap(*env.map);
    } else {
        Environment unrotated = env;
        unrotated.rotationDegrees = 0.0f;
        importance = ImageF(kProceduralWidth, kProceduralWidth / 2);
        for (uint32_t y = 0; y < importance.height; ++y)
            for (uint32_t x = 0; x < importance.width; ++x) {
                const glm::vec2 st((float(x) + 0.5f) / float(importance.width),
                                   (float(y) + 0.5f) / float(importance.height));
                const glm::vec3 radiance = environmentRadiance(unrotated, gpu::latLongDirectionFromImage(st));
                for (int c = 0; c < 3; ++c)
                    importance.at(x, y)[c] = radiance[c];
            }
    }
    return buildEnvironmentDistribution(importance);
}

glm::vec3 EnvironmentDistribution::sample(glm::vec3 u, float& pdfOut) const {
    const uint32_t texel = sampleAlias(table, u.x);
    const glm::vec3 d = gpu::envTexelDirection(texel, width, height, {u.y, u.z});
    pdfOut = pdf(d);
    return d;
}

float EnvironmentDistribution::pdf(glm::vec3 d) const {
    float sinTheta = 0.0f;
    const uint32_t texel = gpu::envTexelOf(d, width, height, sinTheta);
    return gpu::envSolidAnglePdf(table[texel].pdf, width, height, sinTheta);
}

} // namespace penumbra::precompute
