// What one frame writes, kept for the next frame of the same size and display format (an
// interactive viewer's): the G-buffer, the running mean and M2, the path counters, the
// display image, the gather's buffers. TargetCache also knows what the mean holds, so a frame
// of the same scene and settings goes on from it. Frames in flight share these: the device
// runs them in submission order and the recorder's barriers order each frame's uses after the
// last frame's. Only the host-visible copies (FrameReadbacks) are per frame in flight, as the
// host reads one frame's while the device writes the next one's.
#pragma once

#include <array>
#include <optional>

#include "penumbra/renderer.h"
#include "penumbra/settings.h"
#include "render/device.h"
#include "render/passes/deferred.h"
#include "render/passes/dof_gather.h"
#include "render/passes/exposure.h"
#include "render/passes/gbuffer.h"
#include "render/passes/wavefront.h"
#include "vk/recorder.h"
#include "vk/resources.h"

namespace penumbra::render {

struct FrameTargets {
    GBuffer gbuffer;
    vk::Image display;                         // Penumbra's own (a host's image replaces it)
    vk::Buffer mean, m2;                       // one vec4 per pixel each
    vk::BufferView meanTexels, m2Texels;       // R32G32B32A32_SFLOAT views, as the passes read them
    vk::Buffer pathCounters;                   // gpu::PathCountersGpu per pixel (path tracing)
    vk::BufferView pathCounterTexels;          // its R32G32B32A32_UINT view, as the path tracers read it
    ExposureTargets exposure;                  // metered exposure (and what encode binds)
    std::optional<DofTargets> dof;             // DepthOfField::Gather
    std::optional<WavefrontTargets> wavefront; // path tracing
    std::optional<DeferredTiles> deferredTiles; // raster: the deferred pass's tile lists
    uint32_t width = 0, height = 0;

    // What the deferred and path passes fold their samples into.
    Accumulation accumulation() const { return {mean, meanTexels, m2, m2Texels}; }
    PathAccumulation pathAccumulation() const { return {accumulation(), pathCounters, pathCounterTexels}; }
    // The gather's buffers, made the first time a frame of these targets needs them.
    Result<const DofTargets*> gatherTargets(RenderDevice& device);
    // The deferred pass's tile lists, made the first time a frame of these targets shades.
    Result<const DeferredTiles*> tileLists(RenderDevice& device);
    // The wavefront's path state for this shape (made anew when it changes, once the device
    // has finished the frames in flight that use the old one).
    Result<const WavefrontTargets*> wavefrontTargets(RenderDevice& device, uint32_t capacity, uint32_t shadowSlots,
                                                     uint32_t keys);
};

// What the device can bind for these settings' targets, checked before anything is allocated.
Result<void> checkTargetLimits(const vk::Context& ctx, const RenderSettings& s);

// The host-visible copies of one frame: one set per frame in flight, so the host reads a
// finished frame's while the device writes the next frame's.
struct FrameReadbacks {
    vk::Buffer display;                                       // unless a host's image took the frame
    vk::Buffer pathCounters;                                  // path tracing
    vk::Buffer mean, m2;                                      // RenderSettings::readBackRadiance
    std::array<vk::Buffer, gpu::kGBufferAttachments> gbuffer; // RenderSettings::readBackGBuffer
    vk::Buffer exposure;                                      // metered exposure
    uint32_t width = 0, height = 0;

    // Makes the copies a frame of `s` needs that are not made yet (all anew at another size).
    // Only while no frame in flight uses them.
    Result<void> prepare(RenderDevice& device, const RenderSettings& s, bool hostImage);
};

class TargetCache {
public:
    // The targets for this frame: the last frame's when the size and display format are the
    // same (else made anew, once the device has finished the frames in flight that use the old
    // ones, and the accumulation starts again).
    Result<FrameTargets*> get(RenderDevice& device, const RenderSettings& s, VkFormat displayFormat);
    // The sample this frame starts at: the samples the mean holds when it was made from the
    // same scene with the same settings (all but spp and what is read back), camera and focus
    // distance (`focus`, resolved: focusAt and the focus distance it gives are the same lens);
    // else 0.
    uint32_t firstSample(uint64_t scene, const RenderSettings& s, const Camera& camera, float focus) const;
    // After a frame was submitted: what the mean holds once it has finished (when `s`
    // accumulates); the next frame's samples run after it on the device.
    void finished(uint64_t scene, const RenderSettings& s, const Camera& camera, float focus, uint32_t samples);
    // Before a frame: until it has finished, the mean holds nothing to go on from.
    void startFrame() { m_accumulated.reset(); }
    // After a frame that failed: the next frame makes its targets anew (the device is idle).
    void drop() {
        m_targets.reset();
        m_accumulated.reset();
    }

private:
    struct Accumulated {
        uint64_t scene = 0;
        RenderSettings settings; // spp aside
        uint32_t samples = 0;
    };
    static RenderSettings keyOf(const RenderSettings& s, const Camera& camera, float focus);
    std::optional<FrameTargets> m_targets;
    VkFormat m_format = VK_FORMAT_UNDEFINED;
    std::optional<Accumulated> m_accumulated;
};

// The copies into `r` a frame's settings ask for: the display image (unless a host's image
// took it), `radiance` (the mean, or the gather's image) and M2, the path counters, the
// G-buffer, the metered exposure; then makes them visible to the host.
void recordReadbacks(vk::Recorder& rec, const FrameTargets& t, const FrameReadbacks& r, const vk::Buffer& radiance,
                     const RenderSettings& s, bool hostImage);

// The frame's results into `out`, from its host-visible copies: the display image (unless a
// host's image took it), mean and variance, the path counters, the G-buffer, the exposure.
void unpackReadbacks(const FrameReadbacks& r, const RenderSettings& s, bool hostImage, RenderOutput& out);

} // namespace penumbra::render
