// The path-tracing pass: one path per pixel and sample through the BVH, from the camera or
// (hybrid) from the G-buffer's hits, folded into the running mean and M2 with its cost
// counters (passes/path_trace.comp).
#pragma once

#include "render/gpu_bvh.h"
#include "render/gpu_scene.h"
#include "render/passes/gbuffer.h"
#include "render/passes/pass.h"
#include "shared/brdf.h"
#include "shared/environment_gpu.h"
#include "shared/normal_mapping.h"
#include "shared/path_trace.h"
#include "vk/recorder.h"

namespace penumbra::render {

// What decides the path-tracing pipeline's code (its specialisation constants).
struct PathVariant {
    MaterialFeatures features;
    uint32_t brdf = gpu::kBrdfGgx;
    uint32_t normalStrategy = gpu::kNormalStrategyKeller;
    bool fromGBuffer = false;                      // hybrid: paths start at the G-buffer's hits
    uint32_t envSampling = gpu::kEnvSamplingTable; // the light-sampling table it binds follows
    uint32_t sampling = gpu::kSamplingMis;
    bool energyCompensation = false; // shared/brdf.h, BrdfSurface::energyBoost
    bool punctualLights = true;      // the shadow rays toward the scene's lights
    bool emitterSampling = true;     // light samples toward emissive triangles
    bool thinLens = true;            // camera rays from the lens (false: the pinhole's, as at aperture 0)
    bool sobol = false;              // Owen-scrambled Sobol samples (shared/random.h)
    uint32_t environmentKind = gpu::kEnvironmentAnyKind; // the scene's (shared/environment_gpu.h)
    auto operator<=>(const PathVariant&) const = default;
};

// The lighting environment's alias table a path pass samples: by texel or by sphere triangle
// (its variant's envSampling), or a one-entry stand-in nothing reads.
struct LightingTable {
    const vk::Buffer* buffer = nullptr;
    const vk::BufferView* texels = nullptr;
};

// What a path pass folds its samples into: the accumulation and the cost counters
// (gpu::PathCountersGpu per pixel, written as a storage buffer, read through its
// R32G32B32A32_UINT view, as the accumulation is).
struct PathAccumulation {
    Accumulation radiance;
    const vk::Buffer& counters;
    const vk::BufferView& counterTexels;
};

class PathTracePass {
public:
    using Variant = PathVariant;
    static constexpr const char* kName = "path";
    static Result<PathTracePass> create(const PassContext& pc, const Variant& variant);
    // Its pipeline's specialisation constants for `variant` (shared/spec_constants.h).
    static std::vector<vk::SpecConstant> constants(const Variant& variant);
    // The path tracers' common bindings in set 0 (shared/path_trace.h), and what they bind:
    // the scene, the lighting table, the G-buffer's hit channel and the accumulation.
    static std::vector<vk::BindingDesc> bindings();
    static void bind(vk::Bindings& b, const GpuScene& scene, const GpuBvh& bvh, const LightingTable& table,
                     const GBuffer& gbuffer, const PathAccumulation& accum);
    // Reads the scene (BVH, vertices, materials, textures, lights, environments, emitters),
    // the lighting table and, hybrid, the G-buffer's hit channel; folds its sample into `accum`.
    void record(vk::Recorder& rec, const GpuScene& scene, const GpuBvh& bvh, const LightingTable& table,
                const GBuffer& gbuffer, const PathAccumulation& accum, const gpu::PathTraceParams& params) const;

private:
    vk::Pipeline m_pipeline;
};

} // namespace penumbra::render
