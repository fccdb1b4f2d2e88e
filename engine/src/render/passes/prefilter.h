// The prefilter pass: a cube's GGX-prefiltered twin, one roughness per mip level, for the
// split-sum environment lighting (passes/env_prefilter.comp, shared/env_lighting.h).
#pragma once

#include <variant>

#include "render/environment_map.h"
#include "render/passes/pass.h"
#include "shared/cubemap.h"
#include "shared/env_lighting.h"
#include "vk/recorder.h"

namespace penumbra::render {

class PrefilterPass {
public:
    using Variant = std::monostate;
    static constexpr const char* kName = "prefilter";
    static Result<PrefilterPass> create(const PassContext& pc, const Variant&);
    // Samples `source` (a cube with its mips); writes every level of `target` and leaves it
    // sampled by fragment and compute shaders.
    void record(vk::Recorder& rec, const EnvironmentCube& source, const EnvironmentCube& target) const;

private:
    vk::Pipeline m_pipeline;
};

} // namespace penumbra::render
