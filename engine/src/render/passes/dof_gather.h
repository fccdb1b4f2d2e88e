// Depth of field by gathering (DepthOfField::Gather): each pixel of a pinhole image gathers
// the neighbours whose circle of confusion, from the G-buffer's depth, covers it
// (passes/dof_gather.comp, shared/dof.h).
#pragma once

#include <variant>

#include "render/passes/gbuffer.h"
#include "render/passes/pass.h"
#include "shared/dof.h"
#include "vk/recorder.h"

namespace penumbra::render {

// The buffers the gather works in, one frame's (made when a frame first needs them).
struct DofTargets {
    vk::Buffer cocs;  // 8 bytes a pixel: each pixel's radius and depth
    vk::Buffer tiles; // 4 bytes per kDofTile^2 tile: the largest radius over it
    vk::Buffer image; // the result, one vec4 per pixel
    vk::BufferView imageTexels; // R32G32B32A32_SFLOAT view of `image`, as the encode pass reads it
    static Result<DofTargets> create(VkDevice device, vk::MemoryAllocator& alloc, uint32_t width, uint32_t height);
};

class DofGatherPass {
public:
    using Variant = std::monostate;
    static constexpr const char* kName = "dof";
    static Result<DofGatherPass> create(const PassContext& pc, const Variant&);
    // Reads `radiance` (one vec4 per pixel) and the G-buffer's surface channel; writes
    // `targets.image` through its radii and tiles, in two phases.
    void record(vk::Recorder& rec, const vk::Buffer& radiance, const GBuffer& gbuffer, const DofTargets& targets,
                gpu::DofParams params) const;

private:
    vk::Pipeline m_pipeline;
};

} // namespace penumbra::render
