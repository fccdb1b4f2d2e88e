// Scene upload: flatten meshes into one vertex and one index buffer, copy via staging.
#include "render/gpu_scene.h"

#include <vector>

#include "shared/scene_gpu.h"
#include "vk/upload.h"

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

    GpuScene g;
    g.indexCount = uint32_t(indices.size());
    const vk::BufferUpload parts[] = {
        {vertices.data(), vertices.size() * sizeof(gpu::VertexGpu), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, &g.vertices},
        {indices.data(), indices.size() * sizeof(uint32_t),
         VK_BUFFER_USAGE_INDEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, &g.indices},
        {materials.data(), materials.size() * sizeof(gpu::MaterialGpu), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
         &g.materials},
        {&uniforms, sizeof(uniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, &g.uniforms},
    };
    PENUMBRA_TRY(vk::uploadBuffers(ctx, alloc, submitter, parts));
    return g;
}

} // namespace penumbra::render
