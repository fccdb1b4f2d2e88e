// The encode pass: linear radiance (or the path counters' heat ramp) to display values in an
// 8-bit target, Penumbra's own image or a host's (passes/encode.frag, shared/encode.h).
#pragma once

#include "penumbra/settings.h"
#include "penumbra/vulkan_host.h"
#include "render/passes/pass.h"
#include "shared/encode.h"
#include "vk/recorder.h"

namespace penumbra::render {

// The 8-bit image a frame is encoded into: its use (layout included), view and size.
struct EncodeTarget {
    vk::Use use;
    VkImageView view = VK_NULL_HANDLE;
    VkExtent2D extent{};
    // Penumbra's display image, kept in GENERAL.
    static EncodeTarget of(const vk::Image& image);
    // A host's image, in COLOR_ATTACHMENT_OPTIMAL while it is written; `state` says how the
    // host left it.
    static EncodeTarget host(VkImage image, VkImageView view, VkExtent2D extent, vk::SyncState& state);
};

bool isSrgbFormat(VkFormat f);

// A host's image against the frame's settings (penumbra/vulkan_host.h): size, format and
// encoding, layouts.
Result<void> checkHostImage(const HostImage& t, const RenderSettings& s);

// The format of Penumbra's own display image for these settings: _SRGB where the hardware
// encodes (srgb-framebuffer), UNORM for the shader's encodings and for data views.
VkFormat displayFormatFor(const RenderSettings& s);

// Whether a frame of these settings meters its radiance (the exposure pass, automatic or
// meter mode): data views are shown as they are, with no exposure to choose.
bool metersExposure(const RenderSettings& s);

// What decides the encode pipeline: the target's format and its code (the encoding mode
// with its flags, the tone mapping: specialisation constants).
struct EncodeVariant {
    VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;
    uint32_t mode = gpu::kEncodeSrgbFramebuffer; // kEncode*, flags included
    uint32_t tonemap = 0;                        // kTonemap*
    auto operator<=>(const EncodeVariant&) const = default;
};

// What the encode pass does for these settings into a target of `format`, for a mean of
// `samples` samples: its pipeline (encoding mode, tone mapping) and its push constants
// (the exposure).
struct EncodeSetup {
    EncodeVariant variant;
    gpu::EncodeParams params{};
};
EncodeSetup encodeSetup(const RenderSettings& s, VkFormat format, uint32_t samples);

class EncodePass {
public:
    using Variant = EncodeVariant;
    static constexpr const char* kName = "encode";
    static Result<EncodePass> create(const PassContext& pc, const Variant& variant);
    // Its pipeline's specialisation constants for `variant` (shared/spec_constants.h).
    static std::vector<vk::SpecConstant> constants(const Variant& variant);
    // Reads `radiance` (one vec4 per pixel, through its R32G32B32A32_SFLOAT view `radianceTexels`:
    // on lavapipe a texel fetch costs far fewer instructions than a storage-buffer load at
    // per-lane addresses, docs/techniques.md 5.12), for the path-length view `counters`
    // (gpu::PathCountersGpu per pixel), and with kEncodeAutoExposure `exposure` (a
    // gpu::ExposureGpu the exposure pass wrote); writes every pixel of `target`.
    void record(vk::Recorder& rec, const vk::Buffer& radiance, const vk::BufferView& radianceTexels,
                const vk::Buffer& counters, const vk::Buffer& exposure,
                const EncodeTarget& target, const gpu::EncodeParams& params) const;

private:
    vk::Pipeline m_pipeline;
};

} // namespace penumbra::render
