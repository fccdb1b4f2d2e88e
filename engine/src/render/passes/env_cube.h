// The environment-cube pass: the environment (its uniforms and lat-long map) resampled into
// every level of a cube, level 0 from the environment with supersampling, each further level
// the 2x2 mean of the one above (passes/env_cube.comp, cube_downsample.comp).
#pragma once

#include <variant>

#include "penumbra/environment.h"
#include "render/environment_map.h"
#include "render/passes/pass.h"
#include "shared/cubemap.h"
#include "vk/recorder.h"

namespace penumbra::render {

class EnvCubePass {
public:
    using Variant = std::monostate;
    static constexpr const char* kName = "env-cube";
    static Result<EnvCubePass> create(const PassContext& pc, const Variant&);
    // Reads `environment` (a storage buffer of gpu::EnvironmentGpu: the scene's, or its
    // lighting one) and `map`; writes every level of `cube` (samples x samples directions per
    // texel of level 0) and leaves it sampled by fragment and compute shaders.
    void record(vk::Recorder& rec, const vk::Buffer& environment, const EnvironmentMap& map,
                const EnvironmentCube& cube, uint32_t samples) const;
    // Supersampling that keeps level 0 from aliasing the environment: a lat-long map of width
    // W holds W / 4 texels per 90 degrees, a face size texels.
    static uint32_t samplesFor(const Environment& env, uint32_t faceSize);

private:
    vk::Pipeline m_convert;
    vk::Pipeline m_downsample;
};

} // namespace penumbra::render
