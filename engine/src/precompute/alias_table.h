// Vose's construction of an alias table (shared/alias_table.h) from non-negative weights,
// in double precision. Weights that are all zero (or not finite) give the uniform table.
#pragma once

#include <span>
#include <vector>

#include "shared/alias_table.h"

namespace penumbra::precompute {

std::vector<gpu::AliasEntry> buildAliasTable(std::span<const double> weights);

// The item for u in [0, 1), through the shared functions.
uint32_t sampleAlias(std::span<const gpu::AliasEntry> table, float u);

// Sets each entry's pdf to the probability that sampleAlias (or the shaders' aliasSlot and
// aliasPick) really picks it for the 2^24 equally likely uniforms k / 2^24 that shared/random.h
// and the tests draw: counted over all of them (~50 ms), or in O(n) when n is a power of two. A table of n slots
// leaves 2^24 / n fractions per slot for the threshold test, so an item whose threshold is
// below 1 / (2^24 / n) is picked more often than its weight says (at n = 8192 a 1e-5 share
// becomes ~6e-8); with the realised pdf the estimate that divides by it stays unbiased.
// Thresholds that no uniform passes become 0, so off-grid u agree.
void realiseAliasPdfs(std::span<gpu::AliasEntry> table);

} // namespace penumbra::precompute
