// The deferred pass: each pixel's shading from the G-buffer under the punctual lights, the
// prefiltered environment or the ambient term, its emission and the skybox, or one G-buffer
// channel (a debug view), folded into the running mean and M2 (passes/deferred.comp).
#pragma once

#include <array>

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
    const vk::BufferView* irradianceTexels = nullptr; // its nine R32G32B32A32_SFLOAT texels
};

// The tile lists of the shaded view (passes/deferred_classify.comp): the lists' dispatch
// sizes and each list's tiles, room for every tile of the image in each.
struct DeferredTiles {
    vk::Buffer heads; // gpu::DeferredTileListGpu[kDeferredTileLists], also the indirect arguments
    vk::Buffer tiles; // uint32_t[kDeferredTileLists x capacity]
    uint32_t capacity = 0;
    static Result<DeferredTiles> create(VkDevice device, vk::MemoryAllocator& alloc, uint32_t width, uint32_t height);
};

// The shaded view runs in two steps: the classification puts each 8x8 tile into the list of
// what its pixels need (only the background, only surfaces, or both), then one dispatch per
// list, each with a pipeline that holds only that list's code. Debug views shade the whole
// image with one pipeline.
class DeferredPass {
public:
    using Variant = DeferredVariant;
    static constexpr const char* kName = "deferred";
    static Result<DeferredPass> create(const PassContext& pc, const Variant& variant);
    // Its pipelines' specialisation constants for `variant` and the tiles they shade
    // (gpu::kDeferredTiles*; shared/spec_constants.h).
    static std::vector<vk::SpecConstant> constants(const Variant& variant, uint32_t tiles = gpu::kDeferredTilesAll);
    // Reads `gbuffer` and the scene's materials, lights and lighting; folds its sample into
    // `accum`; the shaded view writes the lists in `tiles` first.
    void record(vk::Recorder& rec, const GpuScene& scene, const DeferredLighting& lighting, const GBuffer& gbuffer,
                const DeferredTiles& tiles, const Accumulation& accum, const gpu::DeferredParams& params) const;

private:
    vk::Pipeline m_whole;                                     // debug views: the whole image
    vk::Pipeline m_classify;                                  // the shaded view: the lists,
    std::array<vk::Pipeline, gpu::kDeferredTileLists> m_list; // then each list
};

} // namespace penumbra::render
