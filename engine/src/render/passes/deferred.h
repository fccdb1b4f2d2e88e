// The deferred pass: each pixel's shading from the G-buffer under the punctual lights, the
// prefiltered environment or the ambient term, its emission and the skybox, or one G-buffer
// channel (a debug view), folded into the running mean and M2 (passes/deferred.comp).
#pragma once

#include "render/environment_map.h"
#include "render/gpu_scene.h"
#include "render/passes/gbuffer.h"
#include "render/passes/pass.h"
#include "shared/brdf.h"
#include "shared/deferred.h"
#include "shared/gbuffer.h"
#include "shared/scene_gpu.h"
#include "vk/recorder.h"

namespace penumbra::render {

// What decides the deferred pipeline's code (its specialisation constants).
struct DeferredVariant {
    uint32_t view = gpu::kViewShaded;
    uint32_t brdf = gpu::kBrdfGgx;
    bool environmentLit = false;
    bool energyCompensation = false; // shared/brdf.h, BrdfSurface::energyBoost
    bool skybox = true;              // the background reads the skybox cube (else it is black)
    // The punctual lights: their count (gpu::kLightCountAtRunTime past
    // gpu::kLightCountMaxConstant) and kinds (bit gpu::kLight* of each kind present).
    uint32_t lightCount = gpu::kLightCountAtRunTime;
    uint32_t lightKinds = gpu::kLightKindsAll;
    bool firstSample = false; // writes sample 0 (the mean is the sample): reads nothing
    auto operator<=>(const DeferredVariant&) const = default;
};

// The environment's cubes and irradiance the deferred pass binds: the scene's own, or
// stand-ins that its variant never reads (no environment, or a debug view).
struct DeferredLighting {
    const EnvironmentCube* skybox = nullptr;
    const EnvironmentCube* prefiltered = nullptr;
    const vk::Buffer* irradiance = nullptr; // gpu::IrradianceGpu
};

class DeferredPass {
public:
    using Variant = DeferredVariant;
    static constexpr const char* kName = "deferred";
    static Result<DeferredPass> create(const PassContext& pc, const Variant& variant);
    // Its pipeline's specialisation constants for `variant` (shared/spec_constants.h).
    static std::vector<vk::SpecConstant> constants(const Variant& variant);
    // Reads `gbuffer` and the scene's materials, lights and lighting; reads and writes `mean`
    // and `m2` (one vec4 per pixel).
    void record(vk::Recorder& rec, const GpuScene& scene, const DeferredLighting& lighting, const GBuffer& gbuffer,
                const vk::Buffer& mean, const vk::Buffer& m2, const gpu::DeferredParams& params) const;

private:
    vk::Pipeline m_pipeline;
};

} // namespace penumbra::render
