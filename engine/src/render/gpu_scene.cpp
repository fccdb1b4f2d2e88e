// Scene upload: flatten meshes into one vertex and one index buffer, copy via staging.
#include "render/gpu_scene.h"

#include "precompute/dfg_table.h"
#include "vk/faults.h"
#include "precompute/emitters.h"
#include "precompute/env_distribution.h"
#include "vk/context.h"

#include <algorithm>
#include <vector>

#include "scene/world_triangles.h"
#include "shared/brdf.h"
#include "shared/scene_gpu.h"
#include "shared/wavefront.h"
#include "vk/upload.h"

namespace penumbra::render {

namespace {

// The scene's uniforms and environments: a uniform or storage buffer for the passes that bind
// them so, a uniform texel buffer for the path tracers (lib/path.glsl, loadPathUniforms).
constexpr VkBufferUsageFlags kUniformUsage =
    VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;

// The scene's lights as the shaders read them (shared/scene_gpu.h).
std::vector<gpu::LightGpu> lightsFor(const Scene& scene) {
    std::vector<gpu::LightGpu> out;
    for (const Light& l : scene.lights) {
        gpu::LightGpu g{};
        g.type = l.type == LightType::Point  ? gpu::kLightPoint
                 : l.type == LightType::Spot ? gpu::kLightSpot
                                             : gpu::kLightDirectional;
        g.position = l.position;
        g.direction = glm::normalize(l.direction);
        g.range = l.range;
        g.intensity = l.color * l.intensity;
        // glTF's cone falloff: smooth from the outer cone (0) to the inner one (1).
        const float cosOuter = std::cos(l.outerConeAngle), cosInner = std::cos(l.innerConeAngle);
        g.spotScale = 1.0f / std::max(cosInner - cosOuter, 1e-4f);
        g.spotOffset = -cosOuter * g.spotScale;
        out.push_back(g);
    }
    return out;
}

uint32_t wrapBits(WrapMode m) {
    return m == WrapMode::ClampToEdge ? 1u : m == WrapMode::MirroredRepeat ? 2u : 0u;
}

gpu::TextureSlotGpu slotFor(const Scene& scene, const precompute::PreparedTextures& prepared, const TextureRef& t) {
    gpu::TextureSlotGpu g{gpu::kNoTexture, 0, glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)};
    if (!t.present()) return g;
    const Sampler& s = scene.samplers[t.sampler];
    g.location = prepared.location[size_t(t.image)];
    g.flags = wrapBits(s.wrapU) << gpu::kTexWrapShiftU | wrapBits(s.wrapV) << gpu::kTexWrapShiftV;
    if (s.magFilter == FilterMode::Nearest) g.flags |= gpu::kTexNearest;
    if (!s.mipmaps) g.flags |= gpu::kTexNoMips;
    if (t.texCoord == 1) g.flags |= gpu::kTexUv1;
    const glm::mat3 m = t.transform.matrix(); // column-major: rows are (m[0][r], m[1][r], m[2][r])
    g.transformRow0 = glm::vec3(m[0][0], m[1][0], m[2][0]);
    g.transformRow1 = glm::vec3(m[0][1], m[1][1], m[2][1]);
    return g;
}

gpu::MaterialGpu materialFor(const Scene& scene, const precompute::PreparedTextures& prepared, const Material& m) {
    gpu::MaterialGpu g{};
    g.baseColorFactor = m.baseColorFactor;
    g.emissive = m.emissiveFactor * m.emissiveStrength;
    g.metallic = m.metallicFactor;
    g.roughness = m.roughnessFactor;
    g.normalScale = m.normalScale;
    g.occlusionStrength = m.occlusionStrength;
    g.alphaCutoff = m.alphaCutoff;
    g.specularColor = m.specularColorFactor;
    g.specularFactor = m.specularFactor;
    g.patternColor = m.patternColor;
    g.patternScale = m.patternScale;
    g.pattern = uint32_t(m.procedural);
    g.flags = (m.alphaMode == AlphaMode::Mask ? gpu::kMaterialAlphaMask : 0u) |
              (m.alphaMode == AlphaMode::Blend ? gpu::kMaterialAlphaBlend : 0u) |
              (m.doubleSided ? gpu::kMaterialDoubleSided : 0u);
    g.baseColorTexture = slotFor(scene, prepared, m.baseColorTexture);
    g.metallicRoughnessTexture = slotFor(scene, prepared, m.metallicRoughnessTexture);
    g.normalTexture = slotFor(scene, prepared, m.normalTexture);
    g.occlusionTexture = slotFor(scene, prepared, m.occlusionTexture);
    g.emissiveTexture = slotFor(scene, prepared, m.emissiveTexture);
    return g;
}

// One instance's vertices in world space; tangent handedness flips with a mirroring transform.
void appendVertices(const Mesh& m, const glm::mat4& worldFromLocal, std::vector<gpu::VertexGpu>& out) {
    const glm::mat3 linear(worldFromLocal);
    const glm::mat3 normalFromLocal = glm::transpose(glm::inverse(linear));
    const float handedness = mirrors(worldFromLocal) ? -1.0f : 1.0f;
    for (size_t i = 0; i < m.positions.size(); ++i) {
        gpu::VertexGpu v{};
        v.position = glm::vec3(worldFromLocal * glm::vec4(m.positions[i], 1.0f));
        v.normal = glm::normalize(normalFromLocal * m.normals[i]);
        const glm::vec4 t = m.tangents.empty() ? glm::vec4(1, 0, 0, 1) : m.tangents[i];
        v.tangent = glm::vec4(glm::normalize(linear * glm::vec3(t)), t.w * handedness);
        v.uv0 = m.uv0.empty() ? glm::vec2(0.0f) : m.uv0[i];
        v.uv1 = m.uv1.empty() ? glm::vec2(0.0f) : m.uv1[i];
        v.color = m.colors.empty() ? glm::vec4(1.0f) : m.colors[i];
        v.material = m.material;
        out.push_back(v);
    }
}

// A material's own features and shade key bits (shared/wavefront.h).
ShadeKey shadeKeyOf(const gpu::MaterialGpu& m) {
    auto classOf = [](const gpu::TextureSlotGpu& t) {
        return t.location == gpu::kNoTexture ? 0u : 1u << (t.location >> 16);
    };
    ShadeKey k;
    k.features.baseColorClasses = classOf(m.baseColorTexture);
    k.features.emissiveClasses = classOf(m.emissiveTexture);
    k.features.normalClasses = classOf(m.normalTexture);
    k.features.metallicRoughnessClasses = classOf(m.metallicRoughnessTexture);
    k.features.anyAlphaMask = (m.flags & gpu::kMaterialAlphaMask) != 0;
    k.features.anyPattern = m.pattern != gpu::kPatternPlain;
    const bool normalMap = m.normalTexture.location != gpu::kNoTexture;
    if (m.emissive != glm::vec3(0.0f)) k.bits |= gpu::kShadeEmissive;
    if (normalMap) k.bits |= gpu::kShadeNormalMap;
    if (k.features.anyAlphaMask) k.bits |= gpu::kShadeAlphaMask;
    if (k.features.anyPattern) k.bits |= gpu::kShadePattern;
    // Metallic and roughness are the factors exactly without their texture; a normal map
    // could turn the surface into Lambert (the switch strategy).
    if (m.metallic >= 1.0f && gpu::brdfIsMirror(m.roughness) &&
        m.metallicRoughnessTexture.location == gpu::kNoTexture && !normalMap)
        k.bits |= gpu::kShadeMirror;
    // A black one (a lamp's, often) picks its lobes as the general sampler does only with the
    // general code (specularLobeProbability 1/2 there): its paths go on with no throughput,
    // but their counters would differ.
    const glm::vec3 base = glm::vec3(m.baseColorFactor);
    if (m.metallic == 0.0f && m.specularFactor == 0.0f && 0.2126f * base.r + 0.7152f * base.g + 0.0722f * base.b > 0.0f)
        k.bits |= gpu::kShadeLambert;
    return k;
}

// The shade keys the materials have, in order of their bits, each with the union of its
// materials' features; writes each material's key index into MaterialGpu::shadeKey.
std::vector<ShadeKey> assignShadeKeys(std::vector<gpu::MaterialGpu>& materials) {
    std::vector<ShadeKey> keys;
    std::vector<uint32_t> bits;
    for (const gpu::MaterialGpu& m : materials)
        bits.push_back(shadeKeyOf(m).bits);
    std::vector<uint32_t> distinct = bits;
    std::sort(distinct.begin(), distinct.end());
    distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
    keys.resize(std::max<size_t>(distinct.size(), 1));
    for (size_t i = 0; i < distinct.size(); ++i)
        keys[i].bits = distinct[i];
    for (size_t i = 0; i < materials.size(); ++i) {
        const uint32_t index = uint32_t(std::lower_bound(distinct.begin(), distinct.end(), bits[i]) - distinct.begin());
        materials[i].shadeKey = index;
        keys[index].features |= shadeKeyOf(materials[i]).features;
    }
    return keys;
}

} // namespace

Result<GpuScene> GpuScene::upload(vk::Context& ctx, vk::MemoryAllocator& alloc, vk::Submitter& submitter,
                                  const TextureSetLayout& textureLayout, const Scene& scene,
                                  const WorldTriangles& world) {
    // What the device binds, checked before anything is built: vertices and indices are one
    // buffer each, read as texel buffers as the per-triangle emitter probabilities are.
    const VkPhysicalDeviceLimits& limits = ctx.properties().limits;
    const uint64_t triangles = world.indices.size() / 3;
    // The largest texel buffer of the scene: its vertices (kVertexTexels texels each) or its
    // indices (one each, so never fewer than the BVH's texels of one per triangle).
    const uint64_t texels =
        std::max(uint64_t(world.positions.size()) * gpu::kVertexTexels, uint64_t(world.indices.size()));
    const uint32_t maxTexels = vk::faults().capTexelBufferElements(limits.maxTexelBufferElements);
    if (texels > maxTexels)
        return unsupported("scene: " + std::to_string(triangles) + " triangles (" +
                           std::to_string(world.positions.size()) + " vertices), more than " + ctx.deviceInfo().name +
                           "'s texel buffers hold (maxTexelBufferElements " +
                           std::to_string(maxTexels) + ")");
    const precompute::PreparedTextures prepared = precompute::prepareTextures(scene);
    // Instances are flattened into world space: one vertex buffer for all, in the order of
    // `world`, whose indices (the BVH's triangle order) index it as they index its positions.
    std::vector<gpu::VertexGpu> vertices;
    vertices.reserve(world.positions.size());
    for (const Instance& inst : scene.instances)
        appendVertices(scene.meshes[inst.mesh], inst.worldFromLocal, vertices);
    const std::vector<uint32_t>& indices = world.indices;
    std::vector<gpu::MaterialGpu> materials;
    for (const Material& m : scene.materials)
        materials.push_back(materialFor(scene, prepared, m));
    std::vector<gpu::LightGpu> lights = lightsFor(scene);
    const uint32_t lightCount = uint32_t(lights.size());
    if (lights.empty()) lights.push_back({}); // a texel buffer view needs texels; SceneUniforms counts none
    const gpu::EnvironmentGpu environment = environmentUniforms(scene.environment);
    const Environment lightingEnvironment = lightingEnvironmentOf(scene.environment);
    const gpu::EnvironmentGpu lighting = environmentUniforms(lightingEnvironment);
    const gpu::SceneUniforms uniforms{scene.ambient.sky, lightCount, scene.ambient.ground, 0u};

    const precompute::EmitterList emitters = precompute::buildEmitterList(scene, world);
    std::vector<gpu::AliasEntry> emitterTable = emitters.table;
    for (size_t i = 0; i < emitterTable.size(); ++i)
        emitterTable[i].pad0 = emitters.triangles[i];
    std::vector<float> emitterProbability(emitters.empty() ? 1 : world.indices.size() / 3, 0.0f);
    for (size_t i = 0; i < emitters.triangles.size(); ++i)
        emitterProbability[emitters.triangles[i]] = emitters.table[i].pdf;
    if (emitterTable.empty()) emitterTable.push_back({}); // a view needs texels

    GpuScene g;
    g.indexCount = uint32_t(indices.size());
    g.emitterCount = uint32_t(emitters.triangles.size());
    g.lightCount = lightCount;
    for (uint32_t i = 0; i < lightCount; ++i)
        g.lightKinds |= 1u << lights[i].type;
    g.environmentKind = environment.kind;
    g.shadeKeys = assignShadeKeys(materials);
    for (const ShadeKey& k : g.shadeKeys)
        g.features |= k.features;
    const vk::BufferUpload parts[] = {
        {vertices.data(), vertices.size() * sizeof(gpu::VertexGpu), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT,
         &g.vertices},
        {indices.data(), indices.size() * sizeof(uint32_t), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, &g.indices},
        {materials.data(), materials.size() * sizeof(gpu::MaterialGpu), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT,
         &g.materials},
        {&uniforms, sizeof(uniforms), kUniformUsage, &g.uniforms},
        {lights.data(), lights.size() * sizeof(gpu::LightGpu), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, &g.lights},
        {&environment, sizeof(environment), kUniformUsage, &g.environment},
        {&lighting, sizeof(lighting), kUniformUsage, &g.environmentLighting},
        {precompute::dfgTable().data(), precompute::dfgTable().size() * sizeof(glm::vec2),
         VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, &g.dfg},
        {emitterTable.data(), emitterTable.size() * sizeof(gpu::AliasEntry), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT,
         &g.emitterTable},
        {emitterProbability.data(), emitterProbability.size() * sizeof(float), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT,
         &g.emitterProbability},
    };
    PENUMBRA_TRY(vk::uploadBuffers(ctx, alloc, submitter, parts));
    // The texel-buffer views the shaders read these buffers through.
    const struct {
        const vk::Buffer* buffer;
        VkFormat format;
        vk::BufferView* view;
    } views[] = {{&g.uniforms, VK_FORMAT_R32G32B32A32_UINT, &g.uniformTexels},
                 {&g.environment, VK_FORMAT_R32G32B32A32_UINT, &g.environmentTexels},
                 {&g.environmentLighting, VK_FORMAT_R32G32B32A32_UINT, &g.environmentLightingTexels},
                 {&g.vertices, VK_FORMAT_R32G32B32A32_UINT, &g.vertexTexels},
                 {&g.indices, VK_FORMAT_R32_UINT, &g.indexTexels},
                 {&g.materials, VK_FORMAT_R32G32B32A32_UINT, &g.materialTexels},
                 {&g.lights, VK_FORMAT_R32G32B32A32_UINT, &g.lightTexels},
                 {&g.emitterTable, VK_FORMAT_R32G32B32A32_UINT, &g.emitterTableTexels},
                 {&g.emitterProbability, VK_FORMAT_R32_SFLOAT, &g.emitterProbabilityTexels},
                 {&g.dfg, VK_FORMAT_R32G32_SFLOAT, &g.dfgTexels}};
    for (const auto& v : views) {
        PENUMBRA_ASSIGN(*v.view, vk::BufferView::create(ctx.device(), *v.buffer, v.format));
    }
    PENUMBRA_ASSIGN(g.textures, TextureSet::upload(ctx, alloc, submitter, textureLayout, prepared));
    PENUMBRA_ASSIGN(g.environmentMap, EnvironmentMap::upload(ctx, alloc, submitter, scene.environment));
    return g;
}

Result<void> GpuScene::setEnvironment(vk::Context& ctx, vk::MemoryAllocator& alloc, vk::Submitter& submitter,
                                      const Environment& env) {
    const gpu::EnvironmentGpu full = environmentUniforms(env);
    const gpu::EnvironmentGpu lighting = environmentUniforms(lightingEnvironmentOf(env));
    vk::Buffer newFull, newLighting;
    const vk::BufferUpload parts[] = {{&full, sizeof(full), kUniformUsage, &newFull},
                                      {&lighting, sizeof(lighting), kUniformUsage, &newLighting}};
    PENUMBRA_TRY(vk::uploadBuffers(ctx, alloc, submitter, parts));
    vk::BufferView newFullTexels, newLightingTexels;
    PENUMBRA_ASSIGN(newFullTexels, vk::BufferView::create(ctx.device(), newFull, VK_FORMAT_R32G32B32A32_UINT));
    PENUMBRA_ASSIGN(newLightingTexels, vk::BufferView::create(ctx.device(), newLighting, VK_FORMAT_R32G32B32A32_UINT));
    // Only once all are made: a failure changes nothing. The views go before their buffers.
    environmentTexels = std::move(newFullTexels);
    environmentLightingTexels = std::move(newLightingTexels);
    environment = std::move(newFull);
    environmentLighting = std::move(newLighting);
    return {};
}

Environment lightingEnvironmentOf(const Environment& env) {
    Environment lighting = env;
    if (lighting.kind == EnvironmentKind::Sky && lighting.sky.sunIsLight) lighting.sky.sunIrradiance = 0.0f;
    return lighting;
}

} // namespace penumbra::render
