// Automatic exposure: the log-average luminance of the frame's radiance and the EV that maps
// it to middle grey, reduced on the device (passes/exposure.comp, shared/exposure.h).
#pragma once

#include <variant>

#include "render/passes/pass.h"
#include "shared/exposure.h"
#include "vk/recorder.h"

namespace penumbra::render {

// The buffers the metering works in, one frame's size.
struct ExposureTargets {
    vk::Buffer partials; // gpu::ExposurePartialGpu per phase-0 workgroup
    vk::Buffer result;   // gpu::ExposureGpu: the encode pass reads it, the host gets a copy
    vk::Buffer readback; // the host's copy of `result`
    uint32_t pixels = 0;
    static Result<ExposureTargets> create(VkDevice device, vk::MemoryAllocator& alloc, uint32_t pixels);
};

class ExposurePass {
public:
    using Variant = std::monostate;
    static constexpr const char* kName = "exposure";
    static Result<ExposurePass> create(const PassContext& pc, const Variant&);
    // Reads `radiance` (one vec4 per pixel, targets.pixels of them); writes targets.result
    // through targets.partials, in two phases.
    void record(vk::Recorder& rec, const vk::Buffer& radiance, const ExposureTargets& targets) const;

private:
    vk::Pipeline m_pipeline;
};

} // namespace penumbra::render
