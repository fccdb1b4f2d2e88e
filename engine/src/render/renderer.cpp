// Renderer: device ownership, scene upload, pass sequencing with barriers, readback.
// Per sample: G-buffer (jittered) -> deferred shading, folded into the Welford mean and M2.
// Then: encode -> copy mean, M2 and the display image to host-visible buffers.
#include "penumbra/renderer.h"
#include "penumbra/vulkan_host.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>

#include <glm/gtc/matrix_transform.hpp>

#include "accel/bvh.h"
#include "accel/bvh_flatten.h"
#include "core/random.h"
#include "features/feature_set.h"
#include "render/env_distribution.h"
#include "render/env_sphere.h"
#include "render/gpu_bvh.h"
#include "render/gpu_scene.h"
#include "render/passes.h"
#include "render/variants.h"
#include "settings/settings.h"
#include "scene/world_triangles.h"
#include "shared/brdf.h"
#include "shared/normal_mapping.h"
#include "shared/random.h"
#include "shared/ray_triangle.h"
#include "shared/tonemap.h"
#include "vk/check.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/sync.h"
#include "vk/timestamps.h"
#include "vk/upload.h"

namespace penumbra {


namespace {

constexpr uint32_t kSamplesPerSubmit = 32; // bounds one command buffer's length

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::string versionString(uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
           std::to_string(VK_API_VERSION_PATCH(v));
}

DeviceReport report(uint32_t index, const vk::DeviceCandidate& c) {
    return {index, c.name, std::string(vk::toString(c.kind)), c.driver, versionString(c.apiVersion), c.rejections};
}

// Vulkan clip space: y down, depth 0..1.
glm::mat4 clipFromWorld(const Camera& cam, float aspect) {
    glm::mat4 proj = glm::perspectiveRH_ZO(cam.yFov, aspect, cam.zNear, cam.zFar);
    proj[1][1] *= -1.0f;
    return proj * glm::lookAtRH(cam.position, cam.target, cam.up);
}


bool isSrgbFormat(VkFormat f) {
    return f == VK_FORMAT_R8G8B8A8_SRGB || f == VK_FORMAT_B8G8R8A8_SRGB;
}

// A host's target against the frame's settings (penumbra/vulkan_host.h).
Result<void> checkHostImage(const HostImage& t, const RenderSettings& s) {
    if (!t.image || !t.view) return badInput("host image: image and view must both be given");
    if (t.width != s.width || t.height != s.height)
        return badInput("host image is " + std::to_string(t.width) + "x" + std::to_string(t.height) +
                        " but the settings render " + std::to_string(s.width) + "x" + std::to_string(s.height));
    const bool srgb = isSrgbFormat(t.format);
    if (!srgb && t.format != VK_FORMAT_R8G8B8A8_UNORM && t.format != VK_FORMAT_B8G8R8A8_UNORM)
        return badInput("host image format " + std::to_string(int(t.format)) +
                        " is not R8G8B8A8 or B8G8R8A8, _SRGB or _UNORM");
    if (!isDataView(s.debugView) && srgb != (s.encoding == OutputEncoding::SrgbFramebuffer))
        return badInput(std::string("output encoding ") + std::string(toString(s.encoding)) + " needs " +
                        (srgb ? "a _UNORM" : "an _SRGB") + " host image; this one is " + (srgb ? "_SRGB" : "_UNORM"));
    if (t.newLayout == VK_IMAGE_LAYOUT_UNDEFINED || t.newLayout == VK_IMAGE_LAYOUT_PREINITIALIZED)
        return badInput("host image: newLayout must be a layout an image can be left in");
    return {};
}

uint32_t normalStrategyOf(const RenderSettings& s) {
    return uint32_t(s.normalStrategy);
}

uint32_t brdfOf(const RenderSettings& s) {
    return uint32_t(s.brdf);
}

// The G-buffer pass's parameters for this camera (the jitter is set per sample).
gpu::RasterParams rasterParams(const Camera& camera, const RenderSettings& s) {
    gpu::RasterParams p{};
    p.clipFromWorld = clipFromWorld(camera, float(s.width) / float(s.height));
    p.eye = camera.position;
    p.normalStrategy = normalStrategyOf(s);
    return p;
}

// The cube face size that gives about one texel per pixel at the camera's field of view
// (a face spans 90 degrees), as a power of two in 16..1024.
uint32_t automaticCubeSize(const Camera& camera, uint32_t height) {
    const float texels = 1.5707963f * float(height) / std::max(camera.yFov, 1e-3f);
    uint32_t size = 16;
    while (size < 1024 && float(size) < texels)
        size *= 2;
    return size;
}

// Everything one frame writes. Images stay in GENERAL after their first transition;
// mean and M2 are storage buffers (one vec4 per pixel), the display image is copied out
// from TRANSFER_SRC_OPTIMAL.
struct FrameTargets {
    render::GBuffer gbuffer;
    vk::Image display;
    vk::Buffer mean, m2;
    vk::Buffer meanReadback, m2Readback, displayReadback;
    std::array<vk::Buffer, gpu::kGBufferAttachments> gbufferReadback; // RenderSettings::readBackGBuffer
    vk::Buffer pathCounters, pathCountersReadback;                    // gpu::PathCountersGpu per pixel (path tracing)
    vk::Buffer dofCocs, dofTiles, dofImage; // DepthOfField::Gather's radii and result, made when first needed
};

// The thin lens the camera and settings describe, focused at `focus` metres.
gpu::LensCameraGpu lensCamera(const Camera& camera, const RenderSettings& s, float focus) {
    gpu::LensCameraGpu c{};
    c.position = camera.position;
    c.forward = glm::normalize(camera.target - camera.position);
    c.right = glm::normalize(glm::cross(c.forward, camera.up));
    c.up = glm::cross(c.right, c.forward);
    c.apertureRadius = s.apertureRadius.value_or(camera.apertureRadius);
    c.focusDistance = focus;
    c.blades = s.apertureBlades;
    c.tanHalfFovY = std::tan(0.5f * camera.yFov);
    c.aspect = float(s.width) / float(s.height);
    return c;
}

// The axial depth of the first surface the pinhole ray through pixel's centre meets (every
// triangle tested: one ray, no BVH needed), or nothing.
std::optional<float> depthUnderPixel(const WorldTriangles& world, const gpu::LensCameraGpu& lens, glm::uvec2 pixel,
                                     glm::uvec2 size) {
    const glm::vec2 ndc = (glm::vec2(pixel) + 0.5f) / glm::vec2(size) * 2.0f - 1.0f;
    const glm::vec3 offset = gpu::focalOffset(lens, ndc);
    const glm::vec3 dir = glm::normalize(offset);
    const gpu::RayShear shear = gpu::rayShear(dir);
    float nearest = std::numeric_limits<float>::infinity();
    for (size_t i = 0; i + 2 < world.indices.size(); i += 3) {
        const gpu::TriangleHit h = gpu::intersectTriangle(lens.position, shear, world.positions[world.indices[i]],
                                                          world.positions[world.indices[i + 1]],
                                                          world.positions[world.indices[i + 2]], 0.0f, nearest);
        if (h.hit) nearest = h.t;
    }
    if (!std::isfinite(nearest)) return std::nullopt;
    return nearest * glm::dot(dir, lens.forward);
}

// Sub-pixel offset of sample i, in pixels: the centre for a single sample (not accumulated),
// otherwise uniform in the pixel (an unbiased box-filter estimate).
glm::vec2 jitter(uint64_t seed, uint32_t i, const RenderSettings& s) {
    if (s.spp == 1 && !s.accumulate) return glm::vec2(0.0f);
    const uint64_t key = splitMix64(seed ^ splitMix64(i));
    return glm::vec2(uniformFloat(key), uniformFloat(splitMix64(key))) - 0.5f;
}

} // namespace

struct PreparedScene::Impl {
    uint64_t serial = 0;  // unique per renderer: what progressive accumulation continues
    render::GpuScene gpu; // its environmentCube is the skybox at skyboxFace
    WorldTriangles world; // the BVH's source, and what focus-at picks from
    std::optional<render::GpuBvh> bvh;
    BvhQuality bvhQuality = BvhQuality::Sah; // what `bvh` was built with
    features::SceneTraits traits;            // what decides the effects a render simulates
    std::vector<Camera> cameras;
    Environment environment;
    uint32_t skyboxFace = 0; // 0: not made yet
    double prepareMs = 0.0;
};

PreparedScene::PreparedScene(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}
PreparedScene::PreparedScene(PreparedScene&&) noexcept = default;
PreparedScene& PreparedScene::operator=(PreparedScene&&) noexcept = default;
PreparedScene::~PreparedScene() = default;
double PreparedScene::prepareMs() const {
    return m_impl->prepareMs;
}

struct Renderer::Impl {
    // Declaration order is destruction order reversed: the context goes last.
    std::unique_ptr<vk::Context> ctx;
    std::unique_ptr<vk::MemoryAllocator> alloc;
    vk::Submitter submitter;
    render::TextureSetLayout textureLayout;
    // Pipelines whose code depends on the scene or the settings, made when first needed.
    std::map<render::MaterialFeatures, render::GBufferPass> gbufferPasses;
    std::map<render::DeferredVariant, render::DeferredPass> deferredPasses;
    std::map<render::PathVariant, render::PathTracePass> pathPasses;
    render::EnvCubePass envCube;
    render::PrefilterPass prefilter;
    std::map<VkFormat, render::EncodePass> encoders;
    std::optional<render::DofGatherPass> dofGather;
    // What the deferred pass binds where the scene has no cube of its own (never read there).
    render::EnvironmentCube placeholderCube;
    vk::Buffer placeholderIrradiance;
    // One timestamp pool per command buffer in flight: batch b uses timers[b % 2].
    std::array<vk::TimestampQueries, 2> timers;
    DeviceReport device;

    // Penumbra's submissions finish before anything they use is destroyed (a render that
    // failed half-way may leave some in flight); the host's device is not waited for.
    ~Impl() {
        if (ctx) (void)submitter.waitIdle();
    }
    // Everything a Renderer makes on a context, owned or lent.
    static Result<Renderer> onContext(std::unique_ptr<vk::Context> ctx);
    Error during(const std::string& what, Error e) const;
    Result<void> usable() const;
    Result<void> checkDeviceLimits(const RenderSettings& s) const;
    Result<void> check(const RenderSettings& s, size_t cameraCount, const HostImage* target = nullptr) const;
    Result<FrameTargets> createTargets(uint32_t w, uint32_t h, VkFormat displayFormat);
    Result<void> addReadbacks(FrameTargets& t, const RenderSettings& s);
    Result<const render::EncodePass*> encoder(VkFormat format);
    Result<const render::GBufferPass*> gbufferPass(render::MaterialFeatures features);
    Result<const render::DeferredPass*> deferredPass(render::DeferredVariant variant);
    Result<const render::PathTracePass*> pathPass(render::PathVariant variant);
    Result<void> buildBvh(PreparedScene::Impl& scene, BvhQuality quality);
    Result<void> buildLightingSphere(PreparedScene::Impl& scene);
    Result<void> buildLighting(PreparedScene::Impl& scene);
    Result<void> buildLightingTable(PreparedScene::Impl& scene);
    Result<void> createPlaceholders();
    Result<void> buildSkybox(PreparedScene::Impl& scene, uint32_t face);
    Result<uint32_t> renderSamples(const Camera& camera, const render::GpuScene& gpuScene, const RenderSettings& s,
                                   const render::DeferredLighting& lighting, const render::GBufferPass& gbufferPass,
                                   const render::DeferredPass& deferred, FrameTargets& t, uint32_t firstSample,
                                   FrameTimings& timings);
    Result<uint32_t> tracePaths(const Camera& camera, const render::GpuScene& gpuScene, const render::GpuBvh& bvh,
                                const RenderSettings& s, const gpu::LensCameraGpu& lens,
                                const render::PathTracePass& pass, const render::GBufferPass* gbuffer, FrameTargets& t,
                                uint32_t firstSample, FrameTimings& timings);
    void recordGBuffer(VkCommandBuffer cmd, const render::GBufferPass& pass, const render::GpuScene& scene,
                       const render::GBuffer& gbuffer, const gpu::RasterParams& params,
                       vk::TimestampQueries& timestamps) const;
    template <typename F>
    Result<uint32_t> sampleBatches(const RenderSettings& s, FrameTargets& t, uint32_t firstSample,
                                   FrameTimings& timings, F&& perSample);
    // Depth of field by DepthOfField::Gather: the pinhole G-buffer it reads, then the pass.
    struct GatherJob {
        const render::GBufferPass* gbuffer = nullptr;
        const render::GpuScene* scene = nullptr;
        gpu::RasterParams raster{};
        gpu::DofParams params{};
    };
    Result<void> resolve(const RenderSettings& s, uint32_t samples, const render::EncodePass& encode, FrameTargets& t,
                         vk::TimestampQueries& timer, const GatherJob* gather, const HostImage* host);
    Result<PreparedScene::Impl> prepare(const Scene& scene);
    Result<RenderOutput> render(PreparedScene::Impl& scene, const RenderSettings& s, const HostImage* host);
    Result<FrameTargets*> targetsFor(const RenderSettings& s, VkFormat displayFormat);
    Result<void> addGatherTargets(FrameTargets& t, uint32_t width, uint32_t height);

    // The last frame's targets, reused by the next frame of the same size and kind.
    struct TargetKey {
        uint32_t width = 0, height = 0;
        VkFormat display = VK_FORMAT_UNDEFINED;
        bool operator==(const TargetKey&) const = default;
    };
    std::optional<FrameTargets> lastTargets;
    TargetKey lastTargetKey;

    // What the running mean in lastTargets holds (RenderSettings::accumulate).
    struct Accumulated {
        uint64_t scene = 0;
        RenderSettings settings; // spp aside
        uint32_t samples = 0;
    };
    std::optional<Accumulated> accumulated;
    uint64_t nextSceneSerial = 1;
};

// What this device can bind and render, checked before anything is allocated.
Result<void> Renderer::Impl::checkDeviceLimits(const RenderSettings& s) const {
    const VkPhysicalDeviceLimits& limits = ctx->properties().limits;
    const uint32_t maxSide =
        std::min({limits.maxImageDimension2D, limits.maxFramebufferWidth, limits.maxFramebufferHeight});
    if (s.width > maxSide || s.height > maxSide)
        return unsupported("image size " + std::to_string(s.width) + "x" + std::to_string(s.height) + " exceeds " +
                           device.name + "'s limit of " + std::to_string(maxSide) + " pixels per side");
    // Mean and M2 are one storage buffer each, 16 bytes per pixel, bound whole.
    const uint64_t bytes = uint64_t(s.width) * s.height * 16;
    if (bytes > limits.maxStorageBufferRange)
        return unsupported("image size " + std::to_string(s.width) + "x" + std::to_string(s.height) + " needs " +
                           std::to_string(bytes >> 20) + " MiB per accumulation buffer; " + device.name +
                           " binds at most " + std::to_string(limits.maxStorageBufferRange >> 20) +
                           " MiB (maxStorageBufferRange)");
    return {};
}

Result<FrameTargets> Renderer::Impl::createTargets(uint32_t w, uint32_t h, VkFormat displayFormat) {
    FrameTargets t;
    VkDevice d = ctx->device();
    auto gbuffer = render::GBuffer::create(d, *alloc, w, h);
    PENUMBRA_TRY(gbuffer);
    t.gbuffer = std::move(*gbuffer);
    auto display = vk::Image::create(
        d, *alloc, {w, h, displayFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT});
    PENUMBRA_TRY(display);
    t.display = std::move(*display);
    const VkDeviceSize floatBytes = VkDeviceSize(w) * h * 16, byteBytes = VkDeviceSize(w) * h * 4;
    struct BufferSpec {
        vk::Buffer* buffer;
        VkDeviceSize size;
        VkBufferUsageFlags usage;
        vk::MemoryUsage memory;
    };
    const VkBufferUsageFlags accum = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
    std::vector<BufferSpec> buffers = {
        {&t.mean, floatBytes, accum, vk::MemoryUsage::GpuOnly},
        {&t.pathCounters, floatBytes, accum, vk::MemoryUsage::GpuOnly},
        {&t.pathCountersReadback, floatBytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUsage::Readback},
        {&t.m2, floatBytes, accum, vk::MemoryUsage::GpuOnly},
        {&t.displayReadback, byteBytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUsage::Readback},
    };
    for (const auto& spec : buffers) {
        auto b = vk::Buffer::create(d, *alloc, spec.size, spec.usage, spec.memory);
        PENUMBRA_TRY(b);
        *spec.buffer = std::move(*b);
    }
    return t;
}

// The host-visible copies a frame's settings ask for, made the first time a frame of these
// targets needs them (so asking for them later keeps the accumulation going).
Result<void> Renderer::Impl::addReadbacks(FrameTargets& t, const RenderSettings& s) {
    std::vector<vk::Buffer*> wanted;
    if (s.readBackRadiance && !t.meanReadback.handle()) wanted.insert(wanted.end(), {&t.meanReadback, &t.m2Readback});
    if (s.readBackGBuffer && !t.gbufferReadback[0].handle())
        for (vk::Buffer& b : t.gbufferReadback)
            wanted.push_back(&b);
    for (vk::Buffer* buffer : wanted) {
        auto b = vk::Buffer::create(ctx->device(), *alloc, t.mean.size(), VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                    vk::MemoryUsage::Readback);
        PENUMBRA_TRY(b);
        *buffer = std::move(*b);
    }
    return {};
}

Result<const render::EncodePass*> Renderer::Impl::encoder(VkFormat format) {
    if (auto it = encoders.find(format); it != encoders.end()) return &it->second;
    auto pass = render::EncodePass::create(*ctx, format);
    PENUMBRA_TRY(pass);
    return &encoders.emplace(format, std::move(*pass)).first->second;
}

Result<const render::GBufferPass*> Renderer::Impl::gbufferPass(render::MaterialFeatures features) {
    if (auto it = gbufferPasses.find(features); it != gbufferPasses.end()) return &it->second;
    auto pass = render::GBufferPass::create(*ctx, textureLayout.handle(), features);
    PENUMBRA_TRY(pass);
    return &gbufferPasses.emplace(features, std::move(*pass)).first->second;
}

Result<const render::PathTracePass*> Renderer::Impl::pathPass(render::PathVariant variant) {
    if (auto it = pathPasses.find(variant); it != pathPasses.end()) return &it->second;
    auto pass = render::PathTracePass::create(*ctx, textureLayout.handle(), variant);
    PENUMBRA_TRY(pass);
    return &pathPasses.emplace(variant, std::move(*pass)).first->second;
}

// The BVH over the scene's world triangles, made when a render first traces rays.
Result<void> Renderer::Impl::buildBvh(PreparedScene::Impl& p, BvhQuality quality) {
    if (p.bvh && p.bvhQuality == quality) return {};
    p.bvh.reset();
    accel::BvhBuildOptions options;
    if (quality == BvhQuality::Fast) {
        options.binCount = 4;
        options.maxLeafSize = gpu::kBvhMaxLeafSize;
    }
    auto bvh = accel::buildBvh(p.world.positions, p.world.indices, options);
    PENUMBRA_TRY(bvh);
    auto flat = accel::flattenBvh(*bvh, p.world.positions, p.world.indices);
    PENUMBRA_TRY(flat);
    auto gpu = render::GpuBvh::upload(*ctx, *alloc, submitter, *flat);
    PENUMBRA_TRY(gpu);
    p.bvh = std::move(*gpu);
    p.bvhQuality = quality;
    return {};
}

// The lighting environment as a tessellated sphere's alias table, made when a render first
// samples it that way.
Result<void> Renderer::Impl::buildLightingSphere(PreparedScene::Impl& p) {
    if (p.gpu.lightingSphere.handle()) return {};
    render::EnvironmentSphere sphere = render::buildLightingSphere(render::lightingEnvironmentOf(p.environment));
    if (sphere.table.empty()) sphere.table.push_back({}); // a view needs texels (nothing samples it)
    const vk::BufferUpload parts[] = {{sphere.table.data(), sphere.table.size() * sizeof(gpu::AliasEntry),
                                       VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, &p.gpu.lightingSphere}};
    PENUMBRA_TRY(vk::uploadBuffers(*ctx, *alloc, submitter, parts));
    auto view = vk::BufferView::create(ctx->device(), p.gpu.lightingSphere, VK_FORMAT_R32G32B32A32_UINT);
    PENUMBRA_TRY(view);
    p.gpu.lightingSphereTexels = std::move(*view);
    return {};
}

Result<const render::DeferredPass*> Renderer::Impl::deferredPass(render::DeferredVariant variant) {
    if (auto it = deferredPasses.find(variant); it != deferredPasses.end()) return &it->second;
    auto pass = render::DeferredPass::create(*ctx, variant);
    PENUMBRA_TRY(pass);
    return &deferredPasses.emplace(variant, std::move(*pass)).first->second;
}

// The lighting environment (without a sun a directional light stands for) as a small cube,
// its GGX-prefiltered twin, and its irradiance coefficients from a 16-texel level read back.
Result<void> Renderer::Impl::buildLighting(PreparedScene::Impl& p) {
    render::GpuScene& g = p.gpu;
    if (g.prefilteredCube.image().handle()) return {}; // made for an earlier frame
    constexpr uint32_t kLightingFace = gpu::kPrefilterFaceSize, kIrradianceFace = 16;
    auto lighting = render::EnvironmentCube::create(*ctx, *alloc, kLightingFace);
    PENUMBRA_TRY(lighting);
    auto prefiltered = render::EnvironmentCube::create(*ctx, *alloc, kLightingFace);
    PENUMBRA_TRY(prefiltered);
    const uint32_t irradianceLevel = uint32_t(std::log2(double(kLightingFace / kIrradianceFace)));
    const VkDeviceSize bytes = VkDeviceSize(kIrradianceFace) * kIrradianceFace * 6 * 16;
    auto readback =
        vk::Buffer::create(ctx->device(), *alloc, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUsage::Readback);
    PENUMBRA_TRY(readback);
    auto cmd = submitter.begin();
    PENUMBRA_TRY(cmd);
    envCube.record(*ctx, *cmd, g.environmentLighting, g.environmentMap, *lighting,
                   render::EnvCubePass::samplesFor(p.environment, kLightingFace));
    prefilter.record(*ctx, *cmd, *lighting, *prefiltered);
    vk::transition(*cmd, lighting->image().handle(), VK_IMAGE_ASPECT_COLOR_BIT, vk::kSampledByShaders, vk::kCopySource,
                   lighting->levels(), 6);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, irradianceLevel, 0, 6};
    region.imageExtent = {kIrradianceFace, kIrradianceFace, 1};
    vkCmdCopyImageToBuffer(*cmd, lighting->image().handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback->handle(),
                           1, &region);
    vk::memoryBarrier(*cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                      VK_ACCESS_2_HOST_READ_BIT);
    PENUMBRA_TRY(submitter.submitAndWait(*cmd));
    const gpu::IrradianceGpu irradiance =
        render::irradianceFromCube(static_cast<const float*>(readback->mapped()), kIrradianceFace);
    const vk::BufferUpload parts[] = {
        {&irradiance, sizeof(irradiance), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, &g.irradiance}};
    PENUMBRA_TRY(vk::uploadBuffers(*ctx, *alloc, submitter, parts));
    g.prefilteredCube = std::move(*prefiltered);
    return {};
}

// The lighting environment's alias table (env_distribution.h), made when a render first
// samples it.
Result<void> Renderer::Impl::buildLightingTable(PreparedScene::Impl& p) {
    if (p.gpu.lightingTableSize.x > 0) return {};
    render::EnvironmentDistribution d = render::buildLightingDistribution(render::lightingEnvironmentOf(p.environment));
    if (d.table.empty()) return {}; // no environment: nothing samples it
    const vk::BufferUpload parts[] = {{d.table.data(), d.table.size() * sizeof(gpu::AliasEntry),
                                       VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, &p.gpu.lightingTable}};
    PENUMBRA_TRY(vk::uploadBuffers(*ctx, *alloc, submitter, parts));
    auto view = vk::BufferView::create(ctx->device(), p.gpu.lightingTable, VK_FORMAT_R32G32B32A32_UINT);
    PENUMBRA_TRY(view);
    p.gpu.lightingTableTexels = std::move(*view);
    p.gpu.lightingTableSize = {d.width, d.height};
    return {};
}

// A 1-texel cube and a zero irradiance: bound where the deferred pass's variant reads neither.
Result<void> Renderer::Impl::createPlaceholders() {
    auto cube = render::EnvironmentCube::create(*ctx, *alloc, 1);
    PENUMBRA_TRY(cube);
    placeholderCube = std::move(*cube);
    auto cmd = submitter.begin();
    PENUMBRA_TRY(cmd);
    vk::transition(*cmd, placeholderCube.image().handle(), VK_IMAGE_ASPECT_COLOR_BIT,
                   {VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_NONE, 0}, vk::kSampledByShaders, 1, 6);
    PENUMBRA_TRY(submitter.submitAndWait(*cmd));
    const gpu::IrradianceGpu zero{};
    const vk::BufferUpload parts[] = {
        {&zero, sizeof(zero), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, &placeholderIrradiance}};
    return vk::uploadBuffers(*ctx, *alloc, submitter, parts);
}

// The skybox cube at this face size, made when a render first needs it (kept for the next).
Result<void> Renderer::Impl::buildSkybox(PreparedScene::Impl& p, uint32_t face) {
    if (p.skyboxFace == face) return {};
    auto sky = render::EnvironmentCube::create(*ctx, *alloc, face);
    PENUMBRA_TRY(sky);
    auto cmd = submitter.begin();
    PENUMBRA_TRY(cmd);
    envCube.record(*ctx, *cmd, p.gpu.environment, p.gpu.environmentMap, *sky,
                   render::EnvCubePass::samplesFor(p.environment, face));
    PENUMBRA_TRY(submitter.submitAndWait(*cmd));
    p.gpu.environmentCube = std::move(*sky);
    p.skyboxFace = face;
    return {};
}

// Per sample: the G-buffer with this sample's jitter, then the deferred pass shades it and
// folds it into mean and M2. Batches of kSamplesPerSubmit per command buffer, at most two in
// flight; returns the batch count.
Result<uint32_t> Renderer::Impl::renderSamples(const Camera& camera, const render::GpuScene& gpuScene,
                                               const RenderSettings& s, const render::DeferredLighting& lighting,
                                               const render::GBufferPass& gbufferPass,
                                               const render::DeferredPass& deferred, FrameTargets& t,
                                               uint32_t firstSample, FrameTimings& timings) {
    gpu::RasterParams params = rasterParams(camera, s);
    gpu::DeferredParams shade{};
    // The background needs directions only: the inverse without the camera's translation.
    shade.worldFromClip = glm::inverse(params.clipFromWorld * glm::translate(glm::mat4(1.0f), camera.position));
    shade.eye = camera.position;
    shade.brdf = brdfOf(s);
    shade.invSize = 1.0f / glm::vec2(float(s.width), float(s.height));
    shade.size = {s.width, s.height};
    shade.view = uint32_t(s.debugView);
    shade.focusDistance = std::max(glm::length(camera.target - camera.position), 1e-6f);
    const glm::vec2 pixelToNdc = 2.0f / glm::vec2(float(s.width), float(s.height));
    return sampleBatches(
        s, t, firstSample, timings, [&](VkCommandBuffer cmd, uint32_t i, vk::TimestampQueries& timestamps) {
            params.jitterNdc = jitter(s.seed, i, s) * pixelToNdc;
            shade.jitterNdc = params.jitterNdc;
            shade.sampleIndex = i;
            recordGBuffer(cmd, gbufferPass, gpuScene, t.gbuffer, params, timestamps);
            // The G-buffer is read, and mean/M2 are read and written, by this deferred pass and the next.
            vk::memoryBarrier(cmd,
                              VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                              VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                              VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                              VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
            timestamps.begin(cmd, "deferred");
            deferred.record(*ctx, cmd, gpuScene, lighting, t.gbuffer, t.mean, t.m2, shade);
            timestamps.end(cmd);
        });
}

// Per sample: one path per pixel, folded into mean and M2.
Result<uint32_t> Renderer::Impl::tracePaths(const Camera& camera, const render::GpuScene& gpuScene,
                                            const render::GpuBvh& bvh, const RenderSettings& s,
                                            const gpu::LensCameraGpu& lens, const render::PathTracePass& pass,
                                            const render::GBufferPass* gbuffer, FrameTargets& t, uint32_t firstSample,
                                            FrameTimings& timings) {
    gpu::PathTraceParams params{};
    params.camera = lens;
    params.size = {s.width, s.height};
    params.seed = gpu::foldSeed(s.seed);
    params.maxDepth = s.maxDepth;
    params.rouletteDepth = s.rouletteDepth;
    params.envTableSize = gpuScene.lightingTableSize;
    params.emitterCount = gpuScene.emitterCount;
    params.radianceClamp = s.radianceClamp;
    gpu::RasterParams raster = rasterParams(camera, s); // hybrid: the G-buffer each path starts from
    const glm::vec2 pixelToNdc = 2.0f / glm::vec2(float(s.width), float(s.height));
    return sampleBatches(
        s, t, firstSample, timings, [&](VkCommandBuffer cmd, uint32_t i, vk::TimestampQueries& timestamps) {
            params.sampleIndex = i;
            if (gbuffer) {
                raster.jitterNdc = params.jitterNdc = jitter(s.seed, i, s) * pixelToNdc;
                recordGBuffer(cmd, *gbuffer, gpuScene, t.gbuffer, raster, timestamps);
            }
            // The G-buffer is read, and mean and M2 read and written, by this path pass and the next.
            vk::memoryBarrier(cmd,
                              VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                              VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT |
                                  VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                              VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                              VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
            timestamps.begin(cmd, "path");
            pass.record(*ctx, cmd, gpuScene, bvh, t.gbuffer, t.mean, t.m2, t.pathCounters, params);
            timestamps.end(cmd);
        });
}

// One sample's G-buffer. The previous sample's shading or path pass read it (write after
// read); depth is cleared again.
void Renderer::Impl::recordGBuffer(VkCommandBuffer cmd, const render::GBufferPass& pass, const render::GpuScene& scene,
                                   const render::GBuffer& gbuffer, const gpu::RasterParams& params,
                                   vk::TimestampQueries& timestamps) const {
    vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT,
                      VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT |
                          VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                      VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT |
                          VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT);
    timestamps.begin(cmd, "gbuffer");
    pass.record(*ctx, cmd, scene, gbuffer, params);
    timestamps.end(cmd);
}

// Records perSample(cmd, i, timestamps) for every sample i, kSamplesPerSubmit per command
// buffer, at most two in flight; the first also moves the targets to GENERAL. Returns the
// batch count.
template <typename F>
Result<uint32_t> Renderer::Impl::sampleBatches(const RenderSettings& s, FrameTargets& t, uint32_t firstSample,
                                               FrameTimings& timings, F&& perSample) {
    uint64_t previous = 0;
    uint32_t batch = 0;
    for (uint32_t first = 0; first < s.spp; first += kSamplesPerSubmit, ++batch) {
        auto cmd = submitter.begin();
        PENUMBRA_TRY(cmd);
        // This pool's previous batch (two back) has finished: read it, then reuse it.
        vk::TimestampQueries& timestamps = timers[batch % 2];
        PENUMBRA_TRY(timestamps.drain(timings));
        timestamps.reset(*cmd);
        if (first == 0) {
            for (const vk::Image& channel : t.gbuffer.channels)
                vk::toGeneral(*cmd, channel.handle(), VK_IMAGE_ASPECT_COLOR_BIT);
            vk::toGeneral(*cmd, t.gbuffer.depth.handle(), VK_IMAGE_ASPECT_DEPTH_BIT);
            vk::toGeneral(*cmd, t.display.handle(), VK_IMAGE_ASPECT_COLOR_BIT);
        }
        for (uint32_t i = first; i < std::min(s.spp, first + kSamplesPerSubmit); ++i)
            perSample(*cmd, firstSample + i, timestamps);
        auto value = submitter.submit(*cmd);
        PENUMBRA_TRY(value);
        PENUMBRA_TRY(submitter.wait(previous));
        previous = *value;
    }
    return batch;
}

// Encode the mean for display, then copy mean, M2 and the display image to the host.
// `samples`: how many the mean (and the path counters) hold.
Result<void> Renderer::Impl::resolve(const RenderSettings& s, uint32_t samples, const render::EncodePass& encode,
                                     FrameTargets& t, vk::TimestampQueries& timestamps, const GatherJob* gather,
                                     const HostImage* host) {
    auto cmd = submitter.begin();
    PENUMBRA_TRY(cmd);
    timestamps.reset(*cmd);
    const vk::Buffer* radiance = &t.mean;
    if (gather) {
        // The pinhole's own G-buffer at the pixel centres (the samples' were jittered, or were
        // never made), then the gather from the mean into dofImage.
        recordGBuffer(*cmd, *gather->gbuffer, *gather->scene, t.gbuffer, gather->raster, timestamps);
        vk::memoryBarrier(*cmd,
                          VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                          VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                          VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                          VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT |
                              VK_ACCESS_2_TRANSFER_WRITE_BIT);
        timestamps.begin(*cmd, "dof");
        dofGather->record(*ctx, *cmd, t.mean, t.gbuffer, t.dofCocs, t.dofTiles, t.dofImage, gather->params);
        timestamps.end(*cmd);
        radiance = &t.dofImage;
    }
    vk::memoryBarrier(*cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COPY_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT);
    timestamps.begin(*cmd, "encode");
    const uint32_t tonemap = s.tonemap == Tonemap::Reinhard ? gpu::kTonemapReinhard
                             : s.tonemap == Tonemap::Aces   ? gpu::kTonemapAces
                                                            : gpu::kTonemapNone;
    // The shader's encoding follows from the target it writes: an _SRGB target encodes in
    // hardware, so the shader writes linear values; on UNORM the shader applies the curve.
    const bool srgbTarget = isSrgbFormat(host ? host->format : t.display.desc().format);
    uint32_t mode = gpu::kEncodeSrgbFramebuffer;
    if (srgbTarget && isDataView(s.debugView))
        mode = gpu::kEncodeLinearOnSrgb; // only a host's target: Penumbra's own is UNORM for data
    else if (!srgbTarget)                // srgb-framebuffer always has an _SRGB target, so only these are left
        mode = isDataView(s.debugView) || s.encoding == OutputEncoding::Linear ? gpu::kEncodeLinear
               : s.encoding == OutputEncoding::Pow22                           ? gpu::kEncodePow22
                                                                               : gpu::kEncodeSrgbExact;
    gpu::EncodeParams params{std::exp2(s.exposure), mode, s.width, tonemap};
    if (isDataView(s.debugView)) params.exposureScale = 1.0f, params.tonemap = gpu::kTonemapNone; // shown as they are
    if (s.debugView == DebugView::PathLength) { // the counters' interactions, over samples x max depth
        params.mode |= gpu::kEncodeSourcePathLength;
        params.exposureScale = 1.0f / (float(samples) * float(s.maxDepth));
    }
    constexpr vk::ImageState kWritten{VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                      VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT};
    if (host) {
        // The host's semaphores order its earlier use (the wait) and its later use (the signal).
        vk::transition(*cmd, host->image, VK_IMAGE_ASPECT_COLOR_BIT,
                       {host->oldLayout, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, 0},
                       {VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, kWritten.stage, kWritten.access});
        encode.record(*ctx, *cmd, *radiance, t.pathCounters, host->view, {s.width, s.height}, params);
        timestamps.end(*cmd);
        vk::transition(*cmd, host->image, VK_IMAGE_ASPECT_COLOR_BIT,
                       {VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, kWritten.stage, kWritten.access},
                       {host->newLayout, host->nextStages, host->nextAccess});
    } else {
        encode.record(*ctx, *cmd, *radiance, t.pathCounters, t.display, params);
        timestamps.end(*cmd);
        vk::transition(*cmd, t.display.handle(), VK_IMAGE_ASPECT_COLOR_BIT, kWritten, vk::kCopySource);
    }
    const VkBufferCopy whole{0, 0, t.mean.size()};
    if (s.readBackRadiance) {
        vkCmdCopyBuffer(*cmd, radiance->handle(), t.meanReadback.handle(), 1, &whole);
        vkCmdCopyBuffer(*cmd, t.m2.handle(), t.m2Readback.handle(), 1, &whole);
    }
    if (s.quality != Quality::Raster)
        vkCmdCopyBuffer(*cmd, t.pathCounters.handle(), t.pathCountersReadback.handle(), 1, &whole);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {s.width, s.height, 1};
    if (!host)
        vkCmdCopyImageToBuffer(*cmd, t.display.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                               t.displayReadback.handle(), 1, &region);
    if (s.readBackGBuffer) {
        // The last deferred pass read the G-buffer: only an execution dependency.
        for (size_t i = 0; i < gpu::kGBufferAttachments; ++i) {
            const vk::Image& channel = t.gbuffer.channels[i];
            vk::transition(*cmd, channel.handle(), VK_IMAGE_ASPECT_COLOR_BIT,
                           {VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, 0}, vk::kCopySource);
            vkCmdCopyImageToBuffer(*cmd, channel.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                   t.gbufferReadback[i].handle(), 1, &region);
        }
    }
    vk::memoryBarrier(*cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                      VK_ACCESS_2_HOST_READ_BIT);
    std::vector<HostSemaphore> signals = host ? host->signal : std::vector<HostSemaphore>{};
    for (HostSemaphore& h : signals)
        h.stages |= host->nextStages; // the transition into newLayout happens before the signal
    auto value = host ? submitter.submit(*cmd, host->wait, signals) : submitter.submit(*cmd);
    PENUMBRA_TRY(value);
    return submitter.wait(*value);
}

Result<PreparedScene::Impl> Renderer::Impl::prepare(const Scene& scene) {
    PENUMBRA_TRY(validateScene(scene));
    const auto t0 = std::chrono::steady_clock::now();
    PreparedScene::Impl p;
    p.world = flattenTriangles(scene);
    auto gpuScene = render::GpuScene::upload(*ctx, *alloc, submitter, textureLayout, scene, p.world);
    PENUMBRA_TRY(gpuScene);
    p.gpu = std::move(*gpuScene);
    p.traits = features::sceneTraits(scene);
    p.cameras = scene.cameras;
    p.environment = scene.environment;
    p.prepareMs = msSince(t0);
    p.serial = nextSceneSerial++;
    return p;
}

Result<FrameTargets*> Renderer::Impl::targetsFor(const RenderSettings& s, VkFormat displayFormat) {
    const TargetKey key{s.width, s.height, displayFormat};
    if (!lastTargets || !(lastTargetKey == key)) {
        lastTargets.reset(); // free the old ones first
        accumulated.reset();
        auto targets = createTargets(s.width, s.height, displayFormat);
        PENUMBRA_TRY(targets);
        lastTargets = std::move(*targets);
        lastTargetKey = key;
    }
    PENUMBRA_TRY(addReadbacks(*lastTargets, s));
    return &*lastTargets;
}

// DepthOfField::Gather's buffers, made the first time a frame of these targets needs them.
Result<void> Renderer::Impl::addGatherTargets(FrameTargets& t, uint32_t width, uint32_t height) {
    const VkDeviceSize pixels = VkDeviceSize(width) * height;
    const VkDeviceSize tiles =
        VkDeviceSize((width + gpu::kDofTile - 1) / gpu::kDofTile) * ((height + gpu::kDofTile - 1) / gpu::kDofTile);
    const VkBufferUsageFlags usage =
        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    const std::pair<vk::Buffer*, VkDeviceSize> buffers[] = {
        {&t.dofCocs, 8 * pixels}, {&t.dofTiles, 4 * tiles}, {&t.dofImage, 16 * pixels}};
    for (const auto& [buffer, bytes] : buffers) {
        auto b = vk::Buffer::create(ctx->device(), *alloc, bytes, usage, vk::MemoryUsage::GpuOnly);
        PENUMBRA_TRY(b);
        *buffer = std::move(*b);
    }
    return {};
}

// The settings, against the device and a scene with `cameraCount` cameras.
Result<void> Renderer::Impl::check(const RenderSettings& s, size_t cameraCount, const HostImage* target) const {
    PENUMBRA_TRY(validateSettings(s));
    PENUMBRA_TRY(checkDeviceLimits(s));
    if (s.view)
        PENUMBRA_TRY(validateCamera(*s.view, "view camera"));
    else if (s.camera >= cameraCount)
        return badInput("camera " + std::to_string(s.camera) + " does not exist: the scene has " +
                        std::to_string(cameraCount) + " camera(s), numbered from 0");
    if (target) PENUMBRA_TRY(checkHostImage(*target, s));
    return {};
}

Result<RenderOutput> Renderer::Impl::render(PreparedScene::Impl& scene, const RenderSettings& s,
                                            const HostImage* host) {
    PENUMBRA_TRY(check(s, scene.cameras.size(), host));
    const Camera& camera = s.view ? *s.view : scene.cameras[s.camera];
    RenderOutput out;

    float focus = s.focusDistance.value_or(camera.focusDistance);
    if (s.focusAt) {
        const std::optional<float> depth =
            depthUnderPixel(scene.world, lensCamera(camera, s, focus), *s.focusAt, {s.width, s.height});
        if (!depth)
            return badInput("focus-at pixel (" + std::to_string(s.focusAt->x) + ", " + std::to_string(s.focusAt->y) +
                            ") shows no surface to focus on");
        focus = std::max(*depth, 1e-4f);
    }
    const gpu::LensCameraGpu lens = lensCamera(camera, s, focus);
    out.focusDistance = focus;
    out.features = features::decideFeatures(scene.traits, s, camera);
    const FeatureSet& f = out.features;
    const bool gather = f.active(Effect::DepthOfFieldGather);
    const render::MaterialFeatures materials = render::materialFeaturesFor(scene.gpu.features, f);

    // Only what this frame's effects need is made: each once per scene, kept for later frames.
    auto t0 = std::chrono::steady_clock::now();
    if (f.active(Effect::Skybox))
        PENUMBRA_TRY(
            buildSkybox(scene, s.environmentCubeSize ? s.environmentCubeSize : automaticCubeSize(camera, s.height)));
    if (f.active(Effect::EnvironmentLighting)) PENUMBRA_TRY(buildLighting(scene));
    const uint32_t envSampling = render::envSamplingOf(f);
    if (envSampling == gpu::kEnvSamplingTable) PENUMBRA_TRY(buildLightingTable(scene));
    if (envSampling == gpu::kEnvSamplingSphere) PENUMBRA_TRY(buildLightingSphere(scene));
    if (f.active(Effect::Bvh)) PENUMBRA_TRY(buildBvh(scene, s.bvhQuality));
    out.timings.uploadMs = msSince(t0);
    const render::GpuScene* gpuScene = &scene.gpu;

    t0 = std::chrono::steady_clock::now();
    // Data views are shown as they are: a UNORM target whatever the encoding.
    // A host's image decides its own format (checkHostImage).
    const VkFormat displayFormat = host ? host->format
                                   : s.encoding == OutputEncoding::SrgbFramebuffer && !isDataView(s.debugView)
                                       ? VK_FORMAT_R8G8B8A8_SRGB
                                       : VK_FORMAT_R8G8B8A8_UNORM;
    auto encode = encoder(displayFormat);
    PENUMBRA_TRY(encode);
    auto targets = targetsFor(s, displayFormat);
    PENUMBRA_TRY(targets);
    FrameTargets& t = **targets;

    // Progressive: go on from the last frame's samples when nothing but spp has changed.
    RenderSettings key = s;
    key.spp = 0;
    key.readBackRadiance = key.readBackGBuffer = false; // what is copied out changes no sample
    key.view = camera, key.camera = 0;                  // the camera, however it was given
    uint32_t firstSample = 0;
    if (s.accumulate && accumulated && accumulated->scene == scene.serial && accumulated->settings == key &&
        accumulated->samples <= UINT32_MAX - s.spp)
        firstSample = accumulated->samples;
    accumulated.reset(); // until this frame has finished
    out.spp = firstSample + s.spp;

    GatherJob gatherJob;
    if (gather) {
        if (!dofGather) {
            auto pass = render::DofGatherPass::create(*ctx);
            PENUMBRA_TRY(pass);
            dofGather = std::move(*pass);
        }
        if (!t.dofImage.handle()) PENUMBRA_TRY(addGatherTargets(t, s.width, s.height));
        auto g = gbufferPass(materials);
        PENUMBRA_TRY(g);
        gatherJob.gbuffer = *g;
        gatherJob.scene = gpuScene;
        gatherJob.raster = rasterParams(camera, s);
        gatherJob.params.camera = lens;
        gatherJob.params.size = {s.width, s.height};
        gatherJob.params.scale = float(s.height) / (2.0f * focus * lens.tanHalfFovY);
    }

    Result<uint32_t> batches = 0u;
    if (s.quality != Quality::Raster) {
        // The gather blurs a pinhole image.
        gpu::LensCameraGpu traced = lens;
        if (gather) traced.apertureRadius = 0.0f;
        // Hybrid paths start at the G-buffer, a pinhole's view: with an open thin lens the
        // FeatureSet has no G-buffer, and the path pass traces the camera rays itself.
        const bool hybrid = s.quality == Quality::Hybrid && f.active(Effect::GBuffer);
        auto path = pathPass(render::pathVariantFor(scene.gpu.features, f, s, hybrid));
        PENUMBRA_TRY(path);
        const render::GBufferPass* gbuffer = nullptr;
        if (hybrid) {
            auto g = gbufferPass(materials);
            PENUMBRA_TRY(g);
            gbuffer = *g;
        }
        batches = tracePaths(camera, *gpuScene, *scene.bvh, s, traced, **path, gbuffer, t, firstSample, out.timings);
    } else {
        auto gbuffer = gbufferPass(materials);
        PENUMBRA_TRY(gbuffer);
        const render::DeferredVariant variant = render::deferredVariantFor(f, s);
        auto deferred = deferredPass(variant);
        PENUMBRA_TRY(deferred);
        render::DeferredLighting lighting;
        lighting.skybox = variant.skybox ? &gpuScene->environmentCube : &placeholderCube;
        lighting.prefiltered = variant.environmentLit ? &gpuScene->prefilteredCube : &placeholderCube;
        lighting.irradiance = variant.environmentLit ? &gpuScene->irradiance : &placeholderIrradiance;
        batches = renderSamples(camera, *gpuScene, s, lighting, **gbuffer, **deferred, t, firstSample, out.timings);
    }
    PENUMBRA_TRY(batches);
    vk::TimestampQueries& resolveTimer = timers[*batches % 2]; // its last batch has finished
    PENUMBRA_TRY(resolveTimer.drain(out.timings));
    PENUMBRA_TRY(resolve(s, out.spp, **encode, t, resolveTimer, gather ? &gatherJob : nullptr, host));
    out.timings.renderMs = msSince(t0);
    for (auto& timer : timers)
        PENUMBRA_TRY(timer.drain(out.timings)); // everything has finished

    if (s.accumulate) accumulated = Accumulated{scene.serial, key, out.spp};

    t0 = std::chrono::steady_clock::now();
    if (!host) {
        out.display = Image8(s.width, s.height);
        std::memcpy(out.display.pixels.data(), t.displayReadback.mapped(), out.display.pixels.size());
    }
    if (s.readBackRadiance) {
        out.mean = ImageF(s.width, s.height);
        out.variance = ImageF(s.width, s.height);
        std::memcpy(out.mean.pixels.data(), t.meanReadback.mapped(), out.mean.pixels.size() * sizeof(float));
        const float* m2 = static_cast<const float*>(t.m2Readback.mapped());
        const float toVariance = out.spp > 1 ? 1.0f / float(out.spp - 1) : 0.0f; // unbiased sample variance
        for (size_t i = 0; i < out.variance.pixels.size(); ++i)
            out.variance.pixels[i] = std::max(m2[i], 0.0f) * toVariance;
    }
    if (s.quality != Quality::Raster) {
        const auto* c = static_cast<const gpu::PathCountersGpu*>(t.pathCountersReadback.mapped());
        PathStats& p = out.paths;
        p.paths = uint64_t(s.width) * s.height * out.spp;
        for (size_t i = 0; i < size_t(s.width) * s.height; ++i) {
            p.rays += c[i].rays;
            p.nodeVisits += c[i].nodeVisits;
            p.interactions += c[i].interactions;
            p.rejected += c[i].rejected;
        }
    }
    if (s.readBackGBuffer) {
        ImageU32* channels[] = {&out.gbuffer.hit, &out.gbuffer.surface, &out.gbuffer.albedo, &out.gbuffer.emission};
        static_assert(std::size(channels) == gpu::kGBufferAttachments);
        for (size_t i = 0; i < gpu::kGBufferAttachments; ++i) {
            *channels[i] = ImageU32(s.width, s.height);
            std::memcpy(channels[i]->pixels.data(), t.gbufferReadback[i].mapped(), channels[i]->pixels.size() * 4);
        }
    }
    out.timings.readbackMs = msSince(t0);
    return out;
}

Renderer::Renderer(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;
Renderer::~Renderer() = default;

Result<Renderer> Renderer::create(const RendererCreateInfo& info) {
    vk::ContextOptions options;
    options.validation = info.validation || vk::validationRequestedByEnvironment();
    options.deviceOverride = info.device;
    if (options.deviceOverride.empty())
        if (const char* env = std::getenv("PENUMBRA_DEVICE")) options.deviceOverride = env;
    auto ctx = vk::Context::create(options);
    PENUMBRA_TRY(ctx);
    auto renderer = Impl::onContext(std::move(*ctx));
    if (!renderer) return Error{renderer.error().kind, "setting up the renderer: " + renderer.error().message};
    return renderer;
}

Result<Renderer> Renderer::createOnHostDevice(const HostDevice& host) {
    auto ctx = vk::Context::adopt(host);
    PENUMBRA_TRY(ctx);
    auto renderer = Impl::onContext(std::move(*ctx));
    if (!renderer) return Error{renderer.error().kind, "setting up the renderer: " + renderer.error().message};
    return renderer;
}

Result<Renderer> Renderer::Impl::onContext(std::unique_ptr<vk::Context> ctx) {
    auto impl = std::make_unique<Impl>();
    impl->ctx = std::move(ctx);
    impl->alloc = std::make_unique<vk::MemoryAllocator>(impl->ctx->physicalDevice(), impl->ctx->device());
    auto submitter = vk::Submitter::create(*impl->ctx);
    PENUMBRA_TRY(submitter);
    impl->submitter = std::move(*submitter);
    auto textureLayout = render::TextureSetLayout::create(*impl->ctx);
    PENUMBRA_TRY(textureLayout);
    impl->textureLayout = std::move(*textureLayout);
    auto envCube = render::EnvCubePass::create(*impl->ctx);
    PENUMBRA_TRY(envCube);
    impl->envCube = std::move(*envCube);
    auto prefilter = render::PrefilterPass::create(*impl->ctx);
    PENUMBRA_TRY(prefilter);
    impl->prefilter = std::move(*prefilter);
    PENUMBRA_TRY(impl->createPlaceholders());
    for (auto& timer : impl->timers) {
        // Two timestamps per pass: G-buffer and deferred per sample, plus the resolve's encode.
        auto t = vk::TimestampQueries::create(*impl->ctx, 4 * kSamplesPerSubmit + 2);
        PENUMBRA_TRY(t);
        timer = std::move(*t);
    }
    impl->device = report(impl->ctx->deviceIndex(), impl->ctx->deviceInfo());
    return Renderer(std::move(impl));
}

Result<std::vector<DeviceReport>> Renderer::listDevices() {
    auto cs = vk::Context::listDevices();
    PENUMBRA_TRY(cs);
    std::vector<DeviceReport> out;
    for (uint32_t i = 0; i < cs->size(); ++i)
        out.push_back(report(i, (*cs)[i]));
    return out;
}

// A failure of the device (not of the input) says what was being done, and whether the
// Renderer can go on: after a lost device it cannot, and every later call says so at once.
Error Renderer::Impl::during(const std::string& what, Error e) const {
    if (e.kind != ErrorKind::RenderFailure) return e;
    e.message = what + ": " + e.message;
    if (ctx->lost()) e.message += "; the device is lost: this Renderer cannot be used any more (create a new one)";
    return e;
}

Result<void> Renderer::Impl::usable() const {
    if (ctx->lost())
        return renderFailure("the device " + device.name +
                             " was lost in an earlier call: this Renderer cannot be used any more (create a new one)");
    return {};
}

namespace {
std::string frameName(const RenderSettings& s) {
    return "rendering a " + std::to_string(s.width) + "x" + std::to_string(s.height) + " " +
           std::string(toString(s.quality)) + " frame";
}
} // namespace

Result<RenderOutput> Renderer::render(const Scene& scene, const RenderSettings& settings) {
    PENUMBRA_TRY(m_impl->usable());
    PENUMBRA_TRY(m_impl->check(settings, scene.cameras.size())); // before the upload
    auto prepared = m_impl->prepare(scene);
    if (!prepared) return m_impl->during("preparing the scene", prepared.error());
    auto out = m_impl->render(*prepared, settings, nullptr);
    if (!out) return m_impl->during(frameName(settings), out.error());
    out->timings.uploadMs += prepared->prepareMs;
    return out;
}

Result<PreparedScene> Renderer::prepare(const Scene& scene) {
    PENUMBRA_TRY(m_impl->usable());
    auto p = m_impl->prepare(scene);
    if (!p) return m_impl->during("preparing the scene", p.error());
    return PreparedScene(std::make_unique<PreparedScene::Impl>(std::move(*p)));
}

Result<RenderOutput> Renderer::render(const PreparedScene& scene, const RenderSettings& settings) {
    PENUMBRA_TRY(m_impl->usable());
    auto out = m_impl->render(*scene.m_impl, settings, nullptr);
    if (!out) return m_impl->during(frameName(settings), out.error());
    return out;
}

Result<RenderOutput> Renderer::render(const PreparedScene& scene, const RenderSettings& settings,
                                      const HostImage& target) {
    PENUMBRA_TRY(m_impl->usable());
    auto out = m_impl->render(*scene.m_impl, settings, &target);
    if (!out) return m_impl->during(frameName(settings) + " into the host's image", out.error());
    return out;
}

const DeviceReport& Renderer::device() const {
    return m_impl->device;
}
bool Renderer::validationEnabled() const {
    return m_impl->ctx->validationEnabled();
}
size_t Renderer::validationMessageCount() const {
    return m_impl->ctx->validationLog().count();
}
std::vector<std::string> Renderer::validationMessages() const {
    return m_impl->ctx->validationLog().messages();
}

} // namespace penumbra
