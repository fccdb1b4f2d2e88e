// The prefilter pass (prefilter.h).
#include "render/passes/prefilter.h"

#include <algorithm>

#include "env_prefilter.comp.spv.h"

namespace penumbra::render {

Result<PrefilterPass> PrefilterPass::create(const PassContext& pc, const Variant&) {
    constexpr VkShaderStageFlags kStage = VK_SHADER_STAGE_COMPUTE_BIT;
    const vk::BindingDesc bindings[] = {{gpu::kBindPrefilterSource, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kStage},
                                        {gpu::kBindPrefilterTarget, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, kStage}};
    PrefilterPass p;
    PENUMBRA_ASSIGN(p.m_pipeline, vk::Pipeline::compute(pc.ctx, PENUMBRA_SPIRV(kSpirv_env_prefilter_comp), bindings,
                                                        sizeof(gpu::PrefilterParams)));
    return p;
}

void PrefilterPass::record(vk::Recorder& rec, const EnvironmentCube& source, const EnvironmentCube& target) const {
    using namespace vk::use;
    for (uint32_t level = 0; level < target.levels(); ++level) {
        const uint32_t size = std::max(target.faceSize() >> level, 1u);
        const float roughness = target.levels() > 1 ? float(level) / float(target.levels() - 1) : 0.0f;
        vk::Bindings b;
        b.sampledImage(gpu::kBindPrefilterSource, source.image(), source.cubeView(), source.sampler(), kComputeSampled)
            .storageImage(gpu::kBindPrefilterTarget, target.image(), kComputeWrite, target.levelView(level));
        rec.dispatch(m_pipeline, gpu::PrefilterParams{size, roughness, float(source.faceSize()), source.levels()}, b,
                     groupsFor({size, size}, gpu::kEnvCubeGroupSize, 6));
    }
    rec.require(vk::Use::of(target.image(), vk::use::kSampled)); // ready where it is read, in this submission
}

} // namespace penumbra::render
