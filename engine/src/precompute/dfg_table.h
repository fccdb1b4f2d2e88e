// The split sum's directional-albedo table (shared/env_lighting.h, kDfgSize x kDfgSize per
// BRDF model), integrated once per process from shared/brdf.h's lobes.
#pragma once

#include <vector>

#include <glm/glm.hpp>

namespace penumbra::precompute {

// (a, b) with directional albedo F0 a + b of the lobe at (roughness, N.V), entry
// gpu::dfgIndex(model, r, c) at roughness r / (kDfgSize - 1) and N.V c / (kDfgSize - 1)
// (N.V of 0 taken as 1e-3).
const std::vector<glm::vec2>& dfgTable();

// The table bilinear in N.V and roughness, as lib/dfg.glsl's specularAlbedo reads it.
glm::vec2 dfgLookup(uint32_t model, float roughness, float nv);

} // namespace penumbra::precompute
