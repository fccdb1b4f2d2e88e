// The environment-cube pass (env_cube.h).
#include "render/passes/env_cube.h"

#include <algorithm>

#include "cube_downsample.comp.spv.h"
#include "env_cube.comp.spv.h"

namespace penumbra::render {

Result<EnvCubePass> EnvCubePass::create(const PassContext& pc, const Variant&) {
    constexpr VkShaderStageFlags kStage = VK_SHADER_STAGE_COMPUTE_BIT;
    const vk::BindingDesc convert[] = {{gpu::kBindEnvironment, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                                       {gpu::kBindEnvironmentMap, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kStage},
                                       {gpu::kBindEnvCubeTarget, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, kStage}};
    const vk::BindingDesc downsample[] = {{gpu::kBindEnvCubeSource, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, kStage},
                                          {gpu::kBindEnvCubeTarget, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, kStage}};
    EnvCubePass p;
    PENUMBRA_ASSIGN(p.m_convert, vk::Pipeline::compute(pc.ctx, PENUMBRA_SPIRV(kSpirv_env_cube_comp), convert,
                                                       sizeof(gpu::EnvCubeParams)));
    PENUMBRA_ASSIGN(p.m_downsample, vk::Pipeline::compute(pc.ctx, PENUMBRA_SPIRV(kSpirv_cube_downsample_comp),
                                                          downsample, sizeof(gpu::EnvCubeParams)));
    return p;
}

uint32_t EnvCubePass::samplesFor(const Environment& env, uint32_t faceSize) {
    if (env.kind == EnvironmentKind::LatLong && env.map)
        return std::clamp((env.map->width + 4 * faceSize - 1) / (4 * faceSize), 1u, 8u);
    return env.kind == EnvironmentKind::Sky ? 2u : 1u; // the sun disc's edge
}

void EnvCubePass::record(vk::Recorder& rec, const vk::Buffer& environment, const EnvironmentMap& map,
                         const EnvironmentCube& cube, uint32_t samples) const {
    using namespace vk::use;
    uint32_t size = cube.faceSize();
    // The whole cube is one resource to the recorder: each level's dispatch reads the level
    // above and writes its own, after the one before.
    vk::Bindings convert;
    convert.storageBuffer(gpu::kBindEnvironment, environment, kComputeRead)
        .sampledImage(gpu::kBindEnvironmentMap, map.image(), map.view(), map.sampler(), kComputeSampled)
        .storageImage(gpu::kBindEnvCubeTarget, cube.image(), kComputeWrite, cube.levelView(0));
    rec.dispatch(m_convert, gpu::EnvCubeParams{size, samples, 0, 0}, convert,
                 groupsFor({size, size}, gpu::kEnvCubeGroupSize, 6));
    for (uint32_t level = 1; level < cube.levels(); ++level) {
        size = std::max(size / 2, 1u);
        vk::Bindings down;
        down.storageImage(gpu::kBindEnvCubeSource, cube.image(), kComputeRead, cube.levelView(level - 1))
            .storageImage(gpu::kBindEnvCubeTarget, cube.image(), kComputeWrite, cube.levelView(level));
        rec.dispatch(m_downsample, gpu::EnvCubeParams{size, 1, 0, 0}, down,
                     groupsFor({size, size}, gpu::kEnvCubeGroupSize, 6));
    }
    rec.require(vk::Use::of(cube.image(), vk::use::kSampled)); // ready where it is read, in this submission
}

} // namespace penumbra::render
