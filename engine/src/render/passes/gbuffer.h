// The G-buffer pass: the scene rasterised into the G-buffer (shared/gbuffer.h), per sample
// with its jitter (passes/gbuffer.vert, gbuffer.frag).
#pragma once

#include <array>

#include "render/gpu_scene.h"
#include "render/passes/pass.h"
#include "shared/gbuffer.h"
#include "shared/raster.h"
#include "vk/recorder.h"
#include "vk/resources.h"

namespace penumbra::render {

constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
// Every G-buffer colour attachment (shared/gbuffer.h says why).
constexpr VkFormat kGBufferFormat = VK_FORMAT_R32G32B32A32_UINT;

// The G-buffer of one frame: colour attachments that later passes read as storage images
// (GENERAL), and the depth attachment.
struct GBuffer {
    std::array<vk::Image, gpu::kGBufferAttachments> channels;
    vk::Image depth;
    static Result<GBuffer> create(VkDevice device, vk::MemoryAllocator& alloc, uint32_t width, uint32_t height);
};

class GBufferPass {
public:
    using Variant = MaterialFeatures; // the material code it keeps
    static constexpr const char* kName = "gbuffer";
    static Result<GBufferPass> create(const PassContext& pc, const Variant& features);
    // Reads the scene's vertices, indices, materials and textures; writes every channel of
    // `gbuffer` (its hit channel cleared to kGBufferNoHit; albedo and emission hold values
    // only where something was hit) and its depth.
    void record(vk::Recorder& rec, const GpuScene& scene, const GBuffer& gbuffer,
                const gpu::RasterParams& params) const;

private:
    vk::Pipeline m_pipeline;
};

} // namespace penumbra::render
