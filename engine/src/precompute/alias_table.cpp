// Vose's alias method (see alias_table.h).
#include "precompute/alias_table.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace penumbra::precompute {

std::vector<gpu::AliasEntry> buildAliasTable(std::span<const double> weights) {
    const size_t n = weights.size();
    double total = 0.0;
    for (double w : weights)
        total += std::isfinite(w) && w > 0.0 ? w : 0.0;
    std::vector<gpu::AliasEntry> table(n);
    std::vector<double> scaled(n);
    std::vector<uint32_t> small, large;
    for (size_t i = 0; i < n; ++i) {
        const double w = std::isfinite(weights[i]) && weights[i] > 0.0 ? weights[i] : 0.0;
        const double p = total > 0.0 ? w / total : 1.0 / double(n);
        table[i] = {1.0f, uint32_t(i), float(p), 0u};
        scaled[i] = p * double(n);
        (scaled[i] < 1.0 ? small : large).push_back(uint32_t(i));
    }
    while (!small.empty() && !large.empty()) {
        const uint32_t s = small.back(), l = large.back();
        small.pop_back();
        large.pop_back();
        table[s].threshold = float(scaled[s]);
        table[s].alias = l;
        scaled[l] = (scaled[l] + scaled[s]) - 1.0;
        (scaled[l] < 1.0 ? small : large).push_back(l);
    }
    // What is left holds (up to rounding) exactly one slot's worth: it keeps itself.
    for (uint32_t i : small)
        table[i].threshold = 1.0f;
    for (uint32_t i : large)
        table[i].threshold = 1.0f;
    return table;
}

uint32_t sampleAlias(std::span<const gpu::AliasEntry> table, float u) {
    float fraction = 0.0f;
    const uint32_t slot = gpu::aliasSlot(u, uint32_t(table.size()), fraction);
    return gpu::aliasPick(slot, table[slot], fraction);
}

void realiseAliasPdfs(std::span<gpu::AliasEntry> table) {
    constexpr uint32_t kUniforms = 1u << 24;
    const uint32_t n = uint32_t(table.size());
    std::vector<uint32_t> picked(n, 0), kept(n, 0);
    if (n > 0 && n <= kUniforms && (n & (n - 1)) == 0) {
        // A power of two: u0 n is exact, so slot i sees the fractions j / m, j = 0 .. m - 1,
        // and keeps its item for the ceil(threshold m) of them below the threshold (exact in
        // double). The same counts as the loop below, in O(n).
        const uint32_t m = kUniforms / n;
        for (uint32_t i = 0; i < n; ++i) {
            const double limit = std::ceil(double(table[i].threshold) * m);
            kept[i] = uint32_t(std::clamp(limit, 0.0, double(m)));
            picked[i] += kept[i];
            picked[table[i].alias] += m - kept[i];
        }
    } else
        for (uint32_t k = 0; k < kUniforms; ++k) {
            float fraction = 0.0f;
            const uint32_t slot = gpu::aliasSlot(float(k) * (1.0f / float(kUniforms)), n, fraction);
            const uint32_t item = gpu::aliasPick(slot, table[slot], fraction);
            ++picked[item];
            kept[slot] += item == slot;
        }
    for (uint32_t i = 0; i < n; ++i) {
        if (kept[i] == 0 && table[i].alias != i) table[i].threshold = 0.0f;
        table[i].pdf = float(double(picked[i]) / kUniforms);
    }
}

} // namespace penumbra::precompute
