// The wavefront path tracer: one path per pixel and sample, as a sequence of kernels that each
// run only the paths with work of their kind (Laine, Karras and Aila 2013, "Megakernels
// considered harmful"), because lavapipe runs every instruction of a shader for every lane
// whatever the control flow. Per launch (a stripe of the image at one sample, or several
// samples of a small image at once):
//   start (camera rays, or the G-buffer's hits in hybrid quality)
//   then for each bounce: extend (closest hit) -> escape (environment) | shade, one pipeline
//   per shade key (light samples, material sample, roulette) -> shadow (any hit)
//   finish (the radiance into the running mean and M2, the counters).
// The queues live in device buffers; each kernel is an indirect dispatch of as many
// workgroups as its queue has paths (passes/wavefront_*.comp, shared/wavefront.h).
#pragma once

#include <string>
#include <vector>

#include "render/device.h"
#include "render/gpu_bvh.h"
#include "render/gpu_scene.h"
#include "render/passes/gbuffer.h"
#include "render/passes/pass.h"
#include "render/passes/path_trace.h"
#include "shared/wavefront.h"
#include "vk/recorder.h"

namespace penumbra::render {

// What decides the wavefront's pipelines: the path code (as the path tracer's variant) and
// the scene's shade keys.
struct WavefrontVariant {
    PathVariant path;
    std::vector<ShadeKey> keys;
    auto operator<=>(const WavefrontVariant&) const = default;
};

// The path state and queues for `capacity` paths with `shadowSlots` light samples each.
struct WavefrontTargets {
    vk::Buffer pathA, pathB; // gpu::kWfStateWords 16-byte words a path each (shared/wavefront.h)
    vk::Buffer shadow;       // gpu::kWfShadowWords words a path and slot
    vk::Buffer headsA, headsB, queues;
    vk::BufferView pathATexels, pathBTexels, shadowTexels, queueTexels; // what the kernels read
    vk::Buffer stats; // gpu::KernelStatsGpu per kernel, host-visible
    uint32_t capacity = 0, shadowSlots = 0, keys = 0;

    static Result<WavefrontTargets> create(RenderDevice& device, uint32_t capacity, uint32_t shadowSlots,
                                           uint32_t keys);
};

// One kernel's statistics over a render (RenderOutput::kernels).
struct WavefrontKernelStats {
    const char* name;
    bool shade; // a shade kernel: shadeBits are its key's kShade* bits
    uint32_t shadeBits;
    uint64_t dispatches, items, lanes;
};

// A shade key's bits as words: "emissive+normal-map", "plain" for none.
std::string shadeKeyName(uint32_t bits);

class WavefrontPass {
public:
    using Variant = WavefrontVariant;
    static constexpr const char* kName = "path";
    static Result<WavefrontPass> create(const PassContext& pc, const Variant& variant);

    // Light samples a path may take at one interaction: every punctual light, the
    // environment, an emitter (those the variant has).
    static uint32_t shadowSlots(const Variant& variant, uint32_t lightCount);
    // How a frame's samples are launched: `batch` samples of the whole image at a time when
    // it is small (so every dispatch has about kBatchPaths paths to amortise what a dispatch
    // and its barrier cost; never from the G-buffer, which holds one sample), else one sample
    // at a time, in stripes of `capacity` pixels when a buffer would pass the device's
    // storage-buffer range or a dispatch its workgroup count.
    struct Launch {
        uint32_t capacity; // paths the state holds
        uint32_t batch;    // samples a launch takes
    };
    static constexpr uint64_t kBatchPaths = uint64_t(1) << 18;
    static Launch launchFor(const vk::Context& ctx, const Variant& variant, uint64_t pixels, uint32_t spp,
                            uint32_t shadowSlots);

    // Samples params.sampleIndex .. + `samples` - 1 of every pixel into `accum`, as that many
    // path tracing passes do (`samples` > 1 needs a state of pixels * samples paths);
    // `resetStats` zeroes the statistics first (a render's first).
    void record(vk::Recorder& rec, const GpuScene& scene, const GpuBvh& bvh, const LightingTable& table,
                const GBuffer& gbuffer, const PathAccumulation& accum, const WavefrontTargets& state,
                const gpu::PathTraceParams& params, uint32_t samples, bool resetStats) const;

    // The statistics `state` holds (after the render's submissions finished).
    std::vector<WavefrontKernelStats> stats(const WavefrontTargets& state) const;

private:
    vk::Pipeline m_start, m_extend, m_escape, m_shadow, m_finish;
    std::vector<vk::Pipeline> m_shade;
    std::vector<uint32_t> m_shadeBits;
    bool m_fromGBuffer = false;
};

} // namespace penumbra::render
