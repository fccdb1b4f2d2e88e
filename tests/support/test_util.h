// Small helpers shared by tests: a scratch folder under build/test-output, and a seeded
// random source for rays and points (SplitMix64, the engine's own generator).
#pragma once

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>

#include <glm/glm.hpp>

#include "core/random.h"

namespace penumbra::test {

// shared/brdf.h's model index as `--brdf` names it.
inline const char* brdfModelName(uint32_t model) {
    static const char* const kNames[] = {"ggx",
                                         "blinn-phong",
                                         "beckmann",
                                         "ggx-correlated",
                                         "ggx-cook-torrance",
                                         "beckmann-cook-torrance",
                                         "beckmann-correlated"};
    return model < sizeof(kNames) / sizeof(kNames[0]) ? kNames[model] : "unknown";
}

// build/test-output/<folder>/<name>, with the folder created.
inline std::filesystem::path scratchPath(const std::string& folder, const std::string& name) {
    const std::filesystem::path d = std::filesystem::path(PENUMBRA_TEST_OUTPUT_DIR) / folder;
    std::filesystem::create_directories(d);
    return d / name;
}

struct TestRng {
    uint64_t state;
    float uniform() { return uniformFloat(state = splitMix64(state)); } // [0, 1)
    glm::vec3 inCube() { return glm::vec3(uniform(), uniform(), uniform()) * 2.0f - 1.0f; }
    // Uniform on the unit sphere (rejection from the cube).
    glm::vec3 direction() {
        for (;;) {
            const glm::vec3 v = inCube();
            if (glm::dot(v, v) > 1e-4f && glm::dot(v, v) <= 1.0f) return glm::normalize(v);
        }
    }
    uint32_t below(uint32_t n) { return std::min(uint32_t(uniform() * float(n)), n - 1); }
};

} // namespace penumbra::test
