// The passes of the raster pipeline, each a pipeline plus a record() that declares, in
// its comment, what it reads and writes. The renderer sequences them and places the
// barriers between them.
#pragma once

#include <array>

#include "render/gpu_bvh.h"
#include "render/gpu_scene.h"
#include "shared/brdf.h"
#include "shared/cubemap.h"
#include "shared/deferred.h"
#include "shared/dof.h"
#include "shared/encode.h"
#include "shared/env_lighting.h"
#include "shared/environment_gpu.h"
#include "shared/gbuffer.h"
#include "shared/normal_mapping.h"
#include "shared/path_trace.h"
#include "shared/raster.h"
#include "shared/textures.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace penumbra::render {

constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
// Every G-buffer colour attachment (shared/gbuffer.h says why).
constexpr VkFormat kGBufferFormat = VK_FORMAT_R32G32B32A32_UINT;

// The G-buffer of one frame: colour attachments that the deferred pass reads as storage
// images (all in GENERAL layout after their first transition) and the depth attachment.
struct GBuffer {
    std::array<vk::Image, gpu::kGBufferAttachments> channels;
    vk::Image depth;
    static Result<GBuffer> create(VkDevice device, vk::MemoryAllocator& alloc, uint32_t width, uint32_t height);
};

// Reads the scene buffers and textures; writes `gbuffer` (its hit channel cleared to
// kGBufferNoHit; the others hold values only where something was hit) in GENERAL layout.
class GBufferPass {
public:
    static Result<GBufferPass> create(vk::Context& ctx, VkDescriptorSetLayout textures, MaterialFeatures features);
    void record(const vk::Context& ctx, VkCommandBuffer cmd, const GpuScene& scene, const GBuffer& gbuffer,
                const gpu::RasterParams& params) const;

private:
    vk::Pipeline m_pipeline;
};

// What decides the deferred pipeline's code (its specialisation constants).
struct DeferredVariant {
    uint32_t view = gpu::kViewShaded;
    uint32_t brdf = gpu::kBrdfGgx;
    bool environmentLit = false;
    bool energyCompensation = false; // shared/brdf.h, BrdfSurface::energyBoost
    bool skybox = true;              // the background reads the skybox cube (else it is black)
    auto operator<=>(const DeferredVariant&) const = default;
};

// The environment's cubes and irradiance the deferred pass binds: the scene's own, or
// stand-ins that its variant never reads (no environment, or a debug view).
struct DeferredLighting {
    const EnvironmentCube* skybox = nullptr;
    const EnvironmentCube* prefiltered = nullptr;
    const vk::Buffer* irradiance = nullptr; // gpu::IrradianceGpu
};

// Reads `gbuffer` (storage images, GENERAL) and the scene's lights and environment; reads and
// writes `mean` and `m2` (storage buffers, one vec4 per pixel).
class DeferredPass {
public:
    static Result<DeferredPass> create(vk::Context& ctx, DeferredVariant variant);
    void record(const vk::Context& ctx, VkCommandBuffer cmd, const GpuScene& scene, const DeferredLighting& lighting,
                const GBuffer& gbuffer, const vk::Buffer& mean, const vk::Buffer& m2,
                const gpu::DeferredParams& params) const;

private:
    vk::Pipeline m_pipeline;
};

// What decides the path-tracing pipeline's code (its specialisation constants).
struct PathVariant {
    MaterialFeatures features;
    uint32_t brdf = gpu::kBrdfGgx;
    uint32_t normalStrategy = gpu::kNormalStrategyKeller;
    bool fromGBuffer = false;                      // hybrid: paths start at the G-buffer's hits
    uint32_t envSampling = gpu::kEnvSamplingTable; // kEnvSamplingSphere binds GpuScene::lightingSphere
    uint32_t sampling = gpu::kSamplingMis;
    bool energyCompensation = false; // shared/brdf.h, BrdfSurface::energyBoost
    bool punctualLights = true;      // the shadow rays toward the scene's lights
    bool emitterSampling = true;     // light samples toward emissive triangles
    bool thinLens = true;            // camera rays from the lens (false: the pinhole's, as at aperture 0)
    bool sobol = false;              // Owen-scrambled Sobol samples (shared/random.h)
    auto operator<=>(const PathVariant&) const = default;
};

// Reads the scene (BVH, vertices, materials, textures, lights, environments) and, for the
// hybrid variant, the G-buffer's hit channel (GENERAL); reads and writes `mean` and `m2`
// (storage buffers, one vec4 per pixel) and `counters` (gpu::PathCountersGpu per pixel):
// one path per pixel.
class PathTracePass {
public:
    static Result<PathTracePass> create(vk::Context& ctx, VkDescriptorSetLayout textures, PathVariant variant);
    void record(const vk::Context& ctx, VkCommandBuffer cmd, const GpuScene& scene, const GpuBvh& bvh,
                const GBuffer& gbuffer, const vk::Buffer& mean, const vk::Buffer& m2, const vk::Buffer& counters,
                const gpu::PathTraceParams& params) const;

private:
    vk::Pipeline m_pipeline;
    bool m_sphere = false; // reads the sphere table
};

// Depth of field from the pinhole image `radiance` and the G-buffer's surface channel
// (GENERAL): writes `out` (storage buffers, one vec4 per pixel) through `cocs` (8 bytes a
// pixel) and `tiles` (4 bytes per kDofTile^2 tile, cleared here). Records both phases with
// the barriers between them; the caller orders the reads of `radiance` and the G-buffer after
// their writes.
class DofGatherPass {
public:
    static Result<DofGatherPass> create(vk::Context& ctx);
    void record(const vk::Context& ctx, VkCommandBuffer cmd, const vk::Buffer& radiance, const GBuffer& gbuffer,
                const vk::Buffer& cocs, const vk::Buffer& tiles, const vk::Buffer& out, gpu::DofParams params) const;

private:
    vk::Pipeline m_pipeline;
};

// Reads `radiance` (storage buffer, one vec4 per pixel); writes `target` (colour
// attachment, GENERAL), whose format is _SRGB for kEncodeSrgbFramebuffer, else UNORM.
class EncodePass {
public:
    static Result<EncodePass> create(vk::Context& ctx, VkFormat targetFormat);
    // `counters` (gpu::PathCountersGpu per pixel) is read for DebugView::PathLength.
    void record(const vk::Context& ctx, VkCommandBuffer cmd, const vk::Buffer& radiance, const vk::Buffer& counters,
                const vk::Image& target, const gpu::EncodeParams& params) const;
    // Into a host's image view of `extent`, in COLOR_ATTACHMENT_OPTIMAL.
    void record(const vk::Context& ctx, VkCommandBuffer cmd, const vk::Buffer& radiance, const vk::Buffer& counters,
                VkImageView target, VkExtent2D extent, const gpu::EncodeParams& params) const;

private:
    void draw(const vk::Context& ctx, VkCommandBuffer cmd, const vk::Buffer& radiance, const vk::Buffer& counters,
              const VkRenderingAttachmentInfo& color, VkExtent2D extent, const gpu::EncodeParams& params) const;
    vk::Pipeline m_pipeline;
};

// Reads the scene's environment (uniforms and lat-long map); writes every level of `cube`:
// level 0 from the environment (samples x samples directions per texel), each further
// level the 2x2 mean of the one above. Leaves the cube in SHADER_READ_ONLY layout.
class EnvCubePass {
public:
    static Result<EnvCubePass> create(vk::Context& ctx);
    // `environment` is a uniform buffer of gpu::EnvironmentGpu (the scene's, or its lighting one).
    void record(const vk::Context& ctx, VkCommandBuffer cmd, const vk::Buffer& environment, const EnvironmentMap& map,
                const EnvironmentCube& cube, uint32_t samples) const;
    // Supersampling that keeps level 0 from aliasing the environment: a lat-long map of width
    // W holds W / 4 texels per 90 degrees, a face size texels.
    static uint32_t samplesFor(const Environment& env, uint32_t faceSize);

private:
    vk::Pipeline m_convert;
    vk::Pipeline m_downsample;
};

// Reads `source` (a cube with its mips, SHADER_READ_ONLY); writes every level of `target`
// (kPrefilterFaceSize) with the GGX-prefiltered environment (shared/env_lighting.h), and
// leaves it SHADER_READ_ONLY.
class PrefilterPass {
public:
    static Result<PrefilterPass> create(vk::Context& ctx);
    void record(const vk::Context& ctx, VkCommandBuffer cmd, const EnvironmentCube& source,
                const EnvironmentCube& target) const;

private:
    vk::Pipeline m_pipeline;
};

// The irradiance coefficients of a cube level read back as rgba floats, face-major (6 faces of
// size x size): each texel weighted by its solid angle.
gpu::IrradianceGpu irradianceFromCube(const float* texels, uint32_t size);

} // namespace penumbra::render
