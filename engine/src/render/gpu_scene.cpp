// Scene upload: flatten meshes into one vertex and one index buffer, copy via staging.
#include "render/gpu_scene.h"

#include <vector>

#include "shared/scene_gpu.h"
#include "vk/context.h"
#include "vk/sync.h"

namespace penumbra::render {

Result<GpuScene> GpuScene::upload(vk::Context& ctx, vk::MemoryAllocator& alloc, vk::Submitter& submitter,
                                  const Scene& scene) {
    // Instances are flattened into world space: one vertex and one index buffer for all.
    std::vector<gpu::VertexGpu> vertices;
    std::vector<uint32_t> indices;
    for (const Instance& inst : scene.instances) {
        const Mesh& m = scene.meshes[inst.mesh];
        const glm::mat3 linear(inst.worldFromLocal);
        const glm::mat3 normalFromLocal = glm::transpose(glm::inverse(linear));
        const bool mirrored = glm::determinant(linear) < 0.0f; // a mirroring transform flips the winding
        const uint32_t base = uint32_t(vertices.size());
        for (size_t i = 0; i < m.positions.size(); ++i)
            vertices.push_back({glm::vec3(inst.worldFromLocal * glm::vec4(m.positions[i], 1.0f)),
                                glm::normalize(normalFromLocal * m.normals[i]), m.material});
        for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
            indices.push_back(base + m.indices[t]);
            indices.push_back(base + m.indices[mirrored ? t + 2 : t + 1]);
            indices.push_back(base + m.indices[mirrored ? t + 1 : t + 2]);
        }
    }
    std::vector<gpu::MaterialGpu> materials;
    for (const Material& m : scene.materials)
        materials.push_back({glm::vec3(m.baseColorFactor), uint32_t(m.procedural), m.patternColor, m.patternScale});
    // The raster pass shades one directional light so far: the scene's first.
    gpu::SceneUniforms uniforms{glm::vec3(0.0f, -1.0f, 0.0f), glm::vec3(0.0f), scene.ambient.sky,
                                scene.ambient.ground, scene.background};
    for (const Light& l : scene.lights)
        if (l.type == LightType::Directional) {
            uniforms.sunDirection = glm::normalize(l.direction);
            uniforms.sunIrradiance = l.color * l.intensity;
            break;
        }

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
