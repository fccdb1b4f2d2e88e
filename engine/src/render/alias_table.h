// Vose's construction of an alias table (shared/alias_table.h) from non-negative weights,
// in double precision. Weights that are all zero (or not finite) give the uniform table.
#pragma once

#include <span>
#include <vector>

#include "shared/alias_table.h"

namespace penumbra::render {

std::vector<gpu::AliasEntry> buildAliasTable(std::span<const double> weights);

// The item for u in [0, 1), through the shared functions.
uint32_t sampleAlias(std::span<const gpu::AliasEntry> table, float u);

} // namespace penumbra::render
