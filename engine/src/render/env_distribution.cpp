// Vose's alias method over the environment's texel weights (see env_distribution.h).
#include "render/env_distribution.h"

#include <algorithm>
#include <cmath>

namespace penumbra::render {

EnvironmentDistribution buildEnvironmentDistribution(const ImageF& map) {
    EnvironmentDistribution d;
    d.width = map.width;
    d.height = map.height;
    const size_t n = map.pixelCount();
    std::vector<double> weight(n);
    double total = 0.0;
    for (uint32_t y = 0; y < map.height; ++y) {
        const double sinTheta = std::sin(M_PI * (y + 0.5) / map.height);
        for (uint32_t x = 0; x < map.width; ++x) {
            const float* p = map.at(x, y);
            const double luminance = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
            weight[size_t(y) * map.width + x] = std::isfinite(luminance) ? std::max(luminance, 0.0) * sinTheta : 0.0;
            total += weight[size_t(y) * map.width + x];
        }
    }
    if (!(total > 0.0)) { // nothing bright: the sine weights alone
        total = 0.0;
        for (uint32_t y = 0; y < map.height; ++y)
            for (uint32_t x = 0; x < map.width; ++x)
                total += weight[size_t(y) * map.width + x] = std::sin(M_PI * (y + 0.5) / map.height);
    }
    d.table.resize(n);
    std::vector<double> scaled(n);
    std::vector<uint32_t> small, large;
    for (size_t i = 0; i < n; ++i) {
        const double p = weight[i] / total;
        d.table[i] = {1.0f, uint32_t(i), float(p), 0u};
        scaled[i] = p * double(n);
        (scaled[i] < 1.0 ? small : large).push_back(uint32_t(i));
    }
    while (!small.empty() && !large.empty()) {
        const uint32_t s = small.back(), l = large.back();
        small.pop_back();
        large.pop_back();
        d.table[s].threshold = float(scaled[s]);
        d.table[s].alias = l;
        scaled[l] = (scaled[l] + scaled[s]) - 1.0;
        (scaled[l] < 1.0 ? small : large).push_back(l);
    }
    // What is left holds (up to rounding) exactly one slot's worth: it keeps itself.
    for (uint32_t i : small)
        d.table[i].threshold = 1.0f;
    for (uint32_t i : large)
        d.table[i].threshold = 1.0f;
    return d;
}

glm::vec3 EnvironmentDistribution::sample(glm::vec3 u, float& pdfOut) const {
    float fraction = 0.0f;
    const uint32_t slot = gpu::envAliasSlot(u.x, uint32_t(table.size()), fraction);
    const uint32_t texel = gpu::envAliasPick(slot, table[slot], fraction);
    const glm::vec3 d = gpu::envTexelDirection(texel, width, height, {u.y, u.z});
    pdfOut = pdf(d);
    return d;
}

float EnvironmentDistribution::pdf(glm::vec3 d) const {
    float sinTheta = 0.0f;
    const uint32_t texel = gpu::envTexelOf(d, width, height, sinTheta);
    return gpu::envSolidAnglePdf(table[texel].pdf, width, height, sinTheta);
}

} // namespace penumbra::render
