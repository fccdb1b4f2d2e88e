// The flattened BVH in GPU buffers, with the texel-buffer views lib/bvh.glsl reads them
// through (shared/bvh.h). The device's texel-buffer limit is checked before anything is
// allocated.
#pragma once

#include <vector>

#include "accel/bvh_flatten.h"
#include "vk/commands.h"
#include "vk/pipeline.h"
#include "vk/recorder.h"
#include "vk/resources.h"

namespace penumbra::render {

struct GpuBvh {
    vk::Buffer nodes;                          // gpu::BvhNodeGpu[]
    vk::Buffer triangles;                      // gpu::BvhTriangleGpu[], traversal order
    vk::BufferView nodeTexels, triangleTexels; // R32G32B32A32_UINT views of the two

    // Unsupported (naming buffer, size and limit) when a buffer exceeds maxTexelBufferElements.
    static Result<GpuBvh> upload(vk::Context& ctx, vk::MemoryAllocator& alloc, vk::Submitter& submitter,
                                 const accel::FlatBvh& flat);

    // The kBvhBindingCount bindings starting at `first`, for a pipeline's layout.
    static void addBindings(std::vector<vk::BindingDesc>& out, uint32_t first, VkShaderStageFlags stages);
    // Binds the views at `first` + kBvhBind*, read as `a`.
    void bind(vk::Bindings& b, uint32_t first, vk::Access a) const;
};

// The same check upload() makes, for callers that want to know before flattening.
Result<void> checkBvhFits(const vk::Context& ctx, const accel::FlatBvhBytes& bytes);

} // namespace penumbra::render
