// Scene upload: flatten meshes into one vertex and one index buffer, copy via staging.
#include "render/gpu_scene.h"

#include <vector>

#include "shared/scene_gpu.h"
#include "vk/context.h"
#include "vk/sync.h"

namespace penumbra::render {

Result<GpuScene> GpuScene::upload(vk::Context& ctx, vk::MemoryAllocator& alloc, vk::Submitter& submitter,
                                  const Scene& scene) {
    std::vector<gpu::VertexGpu> vertices;
    std::vector<uint32_t> indices;
    for (const Mesh& m : scene.meshes) {
        const uint32_t base = uint32_t(vertices.size());
        for (size_t i = 0; i < m.positions.size(); ++i)
            vertices.push_back({m.positions[i], m.normals[i], m.material});
        for (uint32_t idx : m.indices)
            indices.push_back(base + idx);
    }
    std::vector<gpu::MaterialGpu> materials;
    for (const Material& m : scene.materials)
        materials.push_back({m.baseColor, m.pattern, m.patternColor, m.patternScale});
    const gpu::SceneUniforms uniforms{glm::normalize(scene.sun.direction), scene.sun.color * scene.sun.illuminance,
                                      scene.ambient.sky, scene.ambient.ground, scene.background};

    struct Part {
        const void* data;
        size_t bytes;
        VkBufferUsageFlags usage;
        vk::Buffer* target;
    };
    GpuScene g;
    g.indexCount = uint32_t(indices.size());
    const Part parts[] = {
        {vertices.data(), vertices.size() * sizeof(gpu::VertexGpu), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, &g.vertices},
        {indices.data(), indices.size() * sizeof(uint32_t),
         VK_BUFFER_USAGE_INDEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, &g.indices},
        {materials.data(), materials.size() * sizeof(gpu::MaterialGpu), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
         &g.materials},
        {&uniforms, sizeof(uniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, &g.uniforms},
    };
    size_t total = 0;
    for (const Part& p : parts)
        total += (p.bytes + 15) & ~size_t(15);
    auto staging =
        vk::Buffer::create(ctx.device(), alloc, total, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUsage::Upload);
    PENUMBRA_TRY(staging);
    auto cmd = submitter.begin();
    PENUMBRA_TRY(cmd);
    size_t offset = 0;
    for (const Part& p : parts) {
        auto b = vk::Buffer::create(ctx.device(), alloc, p.bytes, p.usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                    vk::MemoryUsage::GpuOnly);
        PENUMBRA_TRY(b);
        *p.target = std::move(*b);
        staging->upload(p.data, p.bytes, offset);
        VkBufferCopy region{offset, 0, p.bytes};
        vkCmdCopyBuffer(*cmd, staging->handle(), p.target->handle(), 1, &region);
        offset += (p.bytes + 15) & ~size_t(15);
    }
    vk::memoryBarrier(*cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT);
    auto value = submitter.submit(*cmd);
    PENUMBRA_TRY(value);
    PENUMBRA_TRY(submitter.wait(*value)); // the staging buffer dies with this scope
    return g;
}

} // namespace penumbra::render
