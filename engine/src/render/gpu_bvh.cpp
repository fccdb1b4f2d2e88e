// BVH upload and binding (see gpu_bvh.h).
#include "render/gpu_bvh.h"

#include "vk/context.h"
#include "vk/upload.h"

namespace penumbra::render {

Result<void> checkBvhFits(const vk::Context& ctx, const accel::FlatBvhBytes& bytes) {
    return accel::checkBindingLimits(bytes, ctx.properties().limits.maxTexelBufferElements, ctx.deviceInfo().name);
}

Result<GpuBvh> GpuBvh::upload(vk::Context& ctx, vk::MemoryAllocator& alloc, vk::Submitter& submitter,
                              const accel::FlatBvh& flat) {
    PENUMBRA_TRY(checkBvhFits(ctx, accel::flatBytes(flat)));
    GpuBvh g;
    constexpr VkBufferUsageFlags kUsage = VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
    // Without triangles the buffer is uploadBuffers' minimal one (a texel or more, never read).
    const vk::BufferUpload parts[] = {
        {flat.nodes.data(), flat.nodes.size() * sizeof(gpu::BvhNodeGpu), kUsage, &g.nodes},
        {flat.triangles.data(), flat.triangles.size() * sizeof(gpu::BvhTriangleGpu), kUsage, &g.triangles},
    };
    PENUMBRA_TRY(vk::uploadBuffers(ctx, alloc, submitter, parts));
    PENUMBRA_ASSIGN(g.nodeTexels, vk::BufferView::create(ctx.device(), g.nodes, VK_FORMAT_R32G32B32A32_UINT));
    PENUMBRA_ASSIGN(g.triangleTexels, vk::BufferView::create(ctx.device(), g.triangles, VK_FORMAT_R32G32B32A32_UINT));
    return g;
}

void GpuBvh::addBindings(std::vector<vk::BindingDesc>& out, uint32_t first, VkShaderStageFlags stages) {
    for (uint32_t i = 0; i < gpu::kBvhBindingCount; ++i)
        out.push_back({first + i, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, stages});
}

void GpuBvh::bind(vk::Bindings& b, uint32_t first, vk::Access a) const {
    b.texelBuffer(first + gpu::kBvhBindNodes, nodes, nodeTexels, a)
        .texelBuffer(first + gpu::kBvhBindTriangles, triangles, triangleTexels, a);
}

} // namespace penumbra::render
