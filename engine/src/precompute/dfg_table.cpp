// Integrates the split sum's table: for view v at N.V = c and the lobe of shared/brdf.h,
//   a = integral of lobe (1 - Fc) N.L, b = integral of lobe Fc N.L, Fc = (1 - V.H)^5,
// by 512 GGX-distributed half vectors (Hammersley), each weighted by lobe N.L / pdf(l) with
// pdf(l) = D_ggx(H) N.H / (4 V.H): unbiased for both models (Blinn-Phong's lobe is sampled
// with the GGX distribution of the same alpha, which has the wider tails).
#include "precompute/dfg_table.h"

#include <algorithm>
#include <cmath>

#include "shared/brdf.h"
#include "shared/env_lighting.h"

namespace penumbra::precompute {

namespace {

glm::vec2 integrate(uint32_t model, float roughness, float nv) {
    constexpr uint32_t kSamples = 512;
    const float alpha = gpu::brdfAlpha(roughness);
    const glm::vec3 v(std::sqrt(1.0f - nv * nv), 0.0f, nv);
    double a = 0.0, b = 0.0;
    for (uint32_t i = 0; i < kSamples; ++i) {
        const glm::vec2 u = gpu::hammersley(i, kSamples);
        const glm::vec4 local = gpu::ggxHalfVector(u, alpha);
        const float cosH = local.z, sinH = local.w;
        const glm::vec3 h(local);
        const float vh = glm::dot(v, h);
        if (vh <= 0.0f) continue;
        const glm::vec3 l = 2.0f * vh * h - v;
        if (l.z <= 0.0f) continue;
        const float pdf = gpu::ggxD(cosH, sinH * sinH, alpha) * cosH / (4.0f * vh);
        const float lobe = gpu::microfacetLobe(model, alpha, cosH, sinH * sinH, nv, l.z, vh);
        const double w = double(lobe) * l.z / double(pdf);
        const double m = 1.0 - double(vh), m2 = m * m, fc = m2 * m2 * m;
        a += w * (1.0 - fc);
        b += w * fc;
    }
    return {float(a / kSamples), float(b / kSamples)};
}

} // namespace

const std::vector<glm::vec2>& dfgTable() {
    static const std::vector<glm::vec2> table = [] {
        constexpr uint32_t n = gpu::kDfgSize;
        std::vector<glm::vec2> t(size_t(gpu::kBrdfModelCount) * n * n);
        for (uint32_t model = 0; model < gpu::kBrdfModelCount; ++model)
            for (uint32_t r = 0; r < n; ++r)
                for (uint32_t c = 0; c < n; ++c)
                    t[gpu::dfgIndex(model, r, c)] =
                        integrate(model, float(r) / float(n - 1), std::max(float(c) / float(n - 1), 1e-3f));
        return t;
    }();
    return table;
}

glm::vec2 dfgLookup(uint32_t model, float roughness, float nv) {
    const std::vector<glm::vec2>& t = dfgTable();
    const gpu::DfgCell c = gpu::dfgCell(model, gpu::kBrdfModelCount, roughness, nv);
    const glm::vec2 low = glm::mix(t[c.entries.x], t[c.entries.y], c.weights.x);
    const glm::vec2 high = glm::mix(t[c.entries.z], t[c.entries.w], c.weights.x);
    return glm::mix(low, high, c.weights.y);
}

} // namespace penumbra::precompute
