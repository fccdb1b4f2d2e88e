// The encode pass (encode.h).
#include "render/passes/encode.h"

#include <cmath>

#include "encode.frag.spv.h"
#include "fullscreen.vert.spv.h"
#include "shared/spec_constants.h"
#include "shared/tonemap.h"

namespace penumbra::render {

EncodeTarget EncodeTarget::of(const vk::Image& image) {
    return {vk::Use::of(image, vk::use::kColorAttachment, true), image.view(), image.extent()};
}

EncodeTarget EncodeTarget::host(VkImage image, VkImageView view, VkExtent2D extent, vk::SyncState& state) {
    vk::Access a = vk::use::kColorAttachment;
    a.layout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    return {vk::Use::external(image, VK_IMAGE_ASPECT_COLOR_BIT, state, a), view, extent};
}

bool isSrgbFormat(VkFormat f) {
    return f == VK_FORMAT_R8G8B8A8_SRGB || f == VK_FORMAT_B8G8R8A8_SRGB;
}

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

VkFormat displayFormatFor(const RenderSettings& s) {
    return s.encoding == OutputEncoding::SrgbFramebuffer && !isDataView(s.debugView) ? VK_FORMAT_R8G8B8A8_SRGB
                                                                                     : VK_FORMAT_R8G8B8A8_UNORM;
}

bool metersExposure(const RenderSettings& s) {
    return s.exposureMode != ExposureMode::Manual && !isDataView(s.debugView);
}

EncodeSetup encodeSetup(const RenderSettings& s, VkFormat format, uint32_t samples) {
    // The shader's encoding follows from the target it writes: an _SRGB target encodes in
    // hardware, so the shader writes linear values; on UNORM the shader applies the curve.
    const bool srgbTarget = isSrgbFormat(format);
    uint32_t mode = gpu::kEncodeSrgbFramebuffer;
    if (srgbTarget && isDataView(s.debugView))
        mode = gpu::kEncodeLinearOnSrgb; // only a host's target: Penumbra's own is UNORM for data
    else if (!srgbTarget)                // srgb-framebuffer always has an _SRGB target, so only these are left
        mode = isDataView(s.debugView) || s.encoding == OutputEncoding::Linear ? gpu::kEncodeLinear
               : s.encoding == OutputEncoding::Pow22                           ? gpu::kEncodePow22
                                                                               : gpu::kEncodeSrgbExact;
    EncodeSetup e{{format, mode, uint32_t(s.tonemap)}, {std::exp2(s.exposure), s.width}}; // Tonemap: kTonemap*
    if (isDataView(s.debugView))
        e.params.exposureScale = 1.0f, e.variant.tonemap = gpu::kTonemapNone; // shown as they are
    else if (s.exposureMode == ExposureMode::Auto)
        e.variant.mode |= gpu::kEncodeAutoExposure; // the metered scale
    if (s.debugView == DebugView::PathLength) {     // the counters' interactions, over samples x max depth
        e.variant.mode |= gpu::kEncodeSourcePathLength;
        e.params.exposureScale = 1.0f / (float(samples) * float(s.maxDepth));
    }
    return e;
}

std::vector<vk::SpecConstant> EncodePass::constants(const Variant& variant) {
    return {{gpu::kSpecEncodeMode, variant.mode}, {gpu::kSpecEncodeTonemap, variant.tonemap}};
}

Result<EncodePass> EncodePass::create(const PassContext& pc, const Variant& variant) {
    vk::GraphicsDesc d;
    d.vertex = PENUMBRA_SPIRV(kSpirv_fullscreen_vert);
    d.fragment = PENUMBRA_SPIRV(kSpirv_encode_frag);
    d.fragmentConstants = constants(variant);
    d.colorFormats = {variant.format};
    d.bindings = {{gpu::kBindEncodeRadiance, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT},
                  {gpu::kBindEncodeCounters, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT},
                  {gpu::kBindEncodeExposure, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT}};
    d.pushConstantBytes = sizeof(gpu::EncodeParams);
    d.pushConstantStages = VK_SHADER_STAGE_FRAGMENT_BIT;
    EncodePass p;
    PENUMBRA_ASSIGN(p.m_pipeline, vk::Pipeline::graphics(pc.ctx, d));
    return p;
}

void EncodePass::record(vk::Recorder& rec, const vk::Buffer& radiance, const vk::BufferView& radianceTexels,
                        const vk::Buffer& counters,
                        const vk::Buffer& exposure, const EncodeTarget& target, const gpu::EncodeParams& params) const {
    vk::Bindings b;
    b.texelBuffer(gpu::kBindEncodeRadiance, radiance, radianceTexels, vk::use::kFragmentTexels)
        .storageBuffer(gpu::kBindEncodeCounters, counters, vk::use::kFragmentRead)
        .storageBuffer(gpu::kBindEncodeExposure, exposure, vk::use::kFragmentRead);
    vk::RenderTargets targets;
    targets.colors.push_back({target.use, target.view, VK_ATTACHMENT_LOAD_OP_DONT_CARE, VK_ATTACHMENT_STORE_OP_STORE});
    targets.extent = target.extent;
    rec.beginPass(kName);
    rec.draw(m_pipeline, params, b, targets, 3);
    rec.endPass();
}

} // namespace penumbra::render
