// BVH upload and binding (see gpu_bvh.h).
#include "render/gpu_bvh.h"

#include "vk/context.h"
#include "vk/upload.h"

namespace penumbra::render {

Result<void> checkBvhFits(const vk::Context& ctx, const accel::FlatBvhBytes& bytes) {
    return accel::checkBindingLimits(bytes, ctx.properties().limits.maxStorageBufferRange, ctx.deviceInfo().name);
}

Result<GpuBvh> GpuBvh::upload(vk::Context& ctx, vk::MemoryAllocator& alloc, vk::Submitter& submitter,
                              const accel::FlatBvh& flat) {
    PENUMBRA_TRY(checkBvhFits(ctx, accel::flatBytes(flat)));
    GpuBvh g;
    constexpr VkBufferUsageFlags kUsage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    const vk::BufferUpload parts[] = {
        {flat.nodes.data(), flat.nodes.size() * sizeof(gpu::BvhNodeGpu), kUsage, &g.nodes},
        {flat.vertex0.data(), flat.vertex0.size() * sizeof(glm::vec3), kUsage, &g.vertex[0]},
        {flat.vertex1.data(), flat.vertex1.size() * sizeof(glm::vec3), kUsage, &g.vertex[1]},
        {flat.vertex2.data(), flat.vertex2.size() * sizeof(glm::vec3), kUsage, &g.vertex[2]},
        {flat.triangleIds.data(), flat.triangleIds.size() * sizeof(uint32_t), kUsage, &g.triangleIds},
    };
    PENUMBRA_TRY(vk::uploadBuffers(ctx, alloc, submitter, parts));
    return g;
}

void GpuBvh::addBindings(std::vector<vk::BindingDesc>& out, uint32_t first, VkShaderStageFlags stages) {
    for (uint32_t i = 0; i < gpu::kBvhBindingCount; ++i)
        out.push_back({first + i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, stages});
}

void GpuBvh::push(vk::PushDescriptors& d, uint32_t first) const {
    d.storageBuffer(first + gpu::kBvhBindNodes, nodes.handle())
        .storageBuffer(first + gpu::kBvhBindVertex0, vertex[0].handle())
        .storageBuffer(first + gpu::kBvhBindVertex1, vertex[1].handle())
        .storageBuffer(first + gpu::kBvhBindVertex2, vertex[2].handle())
        .storageBuffer(first + gpu::kBvhBindTriangleIds, triangleIds.handle());
}

} // namespace penumbra::render
