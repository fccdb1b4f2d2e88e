// Frame targets, their reuse and their readbacks (frame_targets.h).
#include "render/frame_targets.h"

#include <algorithm>
#include <cstring>
#include <vector>

#include "render/passes/encode.h"
#include "shared/path_trace.h"
#include "vk/context.h"

namespace penumbra::render {

namespace {

Result<FrameTargets> createTargets(RenderDevice& device, uint32_t w, uint32_t h, VkFormat displayFormat) {
    FrameTargets t;
    t.width = w;
    t.height = h;
    VkDevice d = device.ctx.device();
    PENUMBRA_ASSIGN(t.gbuffer, GBuffer::create(d, device.alloc, w, h));
    PENUMBRA_ASSIGN(t.display,
                    vk::Image::create(
                        d, device.alloc,
                        {w, h, displayFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT}));
    const VkDeviceSize floatBytes = VkDeviceSize(w) * h * 16;
    const VkBufferUsageFlags accum =
        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
    for (vk::Buffer* buffer : {&t.mean, &t.pathCounters, &t.m2})
        PENUMBRA_ASSIGN(*buffer, vk::Buffer::create(d, device.alloc, floatBytes, accum, vk::MemoryUsage::GpuOnly));
    PENUMBRA_ASSIGN(t.meanTexels, vk::BufferView::create(d, t.mean, VK_FORMAT_R32G32B32A32_SFLOAT));
    PENUMBRA_ASSIGN(t.m2Texels, vk::BufferView::create(d, t.m2, VK_FORMAT_R32G32B32A32_SFLOAT));
    PENUMBRA_ASSIGN(t.pathCounterTexels, vk::BufferView::create(d, t.pathCounters, VK_FORMAT_R32G32B32A32_UINT));
    PENUMBRA_ASSIGN(t.exposure, ExposureTargets::create(d, device.alloc, w * h));
    return t;
}

} // namespace

Result<const DofTargets*> FrameTargets::gatherTargets(RenderDevice& device) {
    if (!dof) PENUMBRA_ASSIGN(dof, DofTargets::create(device.ctx.device(), device.alloc, width, height));
    return &*dof;
}

Result<const DeferredTiles*> FrameTargets::tileLists(RenderDevice& device) {
    if (!deferredTiles)
        PENUMBRA_ASSIGN(deferredTiles, DeferredTiles::create(device.ctx.device(), device.alloc, width, height));
    return &*deferredTiles;
}

Result<const WavefrontTargets*> FrameTargets::wavefrontTargets(RenderDevice& device, uint32_t capacity,
                                                               uint32_t shadowSlots, uint32_t keys) {
    if (!wavefront || wavefront->capacity != capacity || wavefront->shadowSlots != shadowSlots ||
        wavefront->keys != keys) {
        if (wavefront) PENUMBRA_TRY(device.submitter.waitIdle()); // a frame in flight may use them
        wavefront.reset();                                        // free the old ones first
        PENUMBRA_ASSIGN(wavefront, WavefrontTargets::create(device, capacity, shadowSlots, keys));
    }
    return &*wavefront;
}

Result<void> checkTargetLimits(const vk::Context& ctx, const RenderSettings& s) {
    const VkPhysicalDeviceLimits& limits = ctx.properties().limits;
    const std::string& name = ctx.deviceInfo().name;
    const uint32_t maxSide =
        std::min({limits.maxImageDimension2D, limits.maxFramebufferWidth, limits.maxFramebufferHeight});
    if (s.width > maxSide || s.height > maxSide)
        return unsupported("image size " + std::to_string(s.width) + "x" + std::to_string(s.height) + " exceeds " +
                           name + "'s limit of " + std::to_string(maxSide) + " pixels per side");
    // Mean and M2 are one storage buffer each, 16 bytes per pixel, bound whole.
    const uint64_t bytes = uint64_t(s.width) * s.height * 16;
    if (bytes > limits.maxStorageBufferRange)
        return unsupported("image size " + std::to_string(s.width) + "x" + std::to_string(s.height) + " needs " +
                           std::to_string(bytes >> 20) + " MiB per accumulation buffer; " + name + " binds at most " +
                           std::to_string(limits.maxStorageBufferRange >> 20) + " MiB (maxStorageBufferRange)");
    // The deferred, encode and path passes read mean and M2 (the path passes their counters too)
    // as texel buffers of one texel a pixel.
    const uint64_t pixels = uint64_t(s.width) * s.height;
    if (pixels > limits.maxTexelBufferElements)
        return unsupported("image size " + std::to_string(s.width) + "x" + std::to_string(s.height) + " has " +
                           std::to_string(pixels) + " pixels; " + name + "'s texel buffers hold at most " +
                           std::to_string(limits.maxTexelBufferElements) + " (maxTexelBufferElements)");
    return {};
}

Result<FrameTargets*> TargetCache::get(RenderDevice& device, const RenderSettings& s, VkFormat displayFormat) {
    if (!m_targets || m_targets->width != s.width || m_targets->height != s.height || m_format != displayFormat) {
        if (m_targets) PENUMBRA_TRY(device.submitter.waitIdle()); // a frame in flight may use them
        m_targets.reset();                                        // free the old ones first
        m_accumulated.reset();
        PENUMBRA_ASSIGN(m_targets, createTargets(device, s.width, s.height, displayFormat));
        m_format = displayFormat;
    }
    return &*m_targets;
}

Result<void> FrameReadbacks::prepare(RenderDevice& device, const RenderSettings& s, bool hostImage) {
    if (width != s.width || height != s.height) *this = FrameReadbacks{};
    width = s.width, height = s.height;
    const VkDeviceSize floatBytes = VkDeviceSize(s.width) * s.height * 16;
    struct Wanted {
        vk::Buffer* buffer;
        VkDeviceSize bytes;
    };
    std::vector<Wanted> wanted;
    const auto want = [&](vk::Buffer& b, VkDeviceSize bytes, bool needed) {
        if (needed && !b.handle()) wanted.push_back({&b, bytes});
    };
    want(display, VkDeviceSize(s.width) * s.height * 4, !hostImage);
    want(pathCounters, floatBytes, s.quality != Quality::Raster);
    want(mean, floatBytes, s.readBackRadiance);
    want(m2, floatBytes, s.readBackRadiance);
    for (vk::Buffer& b : gbuffer)
        want(b, floatBytes, s.readBackGBuffer);
    want(exposure, sizeof(gpu::ExposureGpu), metersExposure(s));
    for (const Wanted& w : wanted)
        PENUMBRA_ASSIGN(*w.buffer, vk::Buffer::create(device.ctx.device(), device.alloc, w.bytes,
                                                      VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUsage::Readback));
    return {};
}

RenderSettings TargetCache::keyOf(const RenderSettings& s, const Camera& camera, float focus) {
    RenderSettings key = s;
    key.spp = 0;
    key.readBackRadiance = key.readBackGBuffer = false; // what is copied out changes no sample
    key.view = camera, key.camera = 0;                  // the camera, however it was given
    key.focusAt.reset(), key.focusDistance = focus;     // the focus, however it was given
    // The encode pass's alone, after the mean: a viewer's exposure and tone mapping change
    // what is shown, not what accumulates.
    key.exposure = 0.0f, key.exposureMode = ExposureMode::Manual, key.tonemap = Tonemap::None;
    return key;
}

uint32_t TargetCache::firstSample(uint64_t scene, const RenderSettings& s, const Camera& camera, float focus) const {
    if (s.accumulate && m_accumulated && m_accumulated->scene == scene &&
        m_accumulated->settings == keyOf(s, camera, focus) && m_accumulated->samples <= UINT32_MAX - s.spp)
        return m_accumulated->samples;
    return 0;
}

void TargetCache::finished(uint64_t scene, const RenderSettings& s, const Camera& camera, float focus,
                           uint32_t samples) {
    if (s.accumulate) m_accumulated = Accumulated{scene, keyOf(s, camera, focus), samples};
}

void recordReadbacks(vk::Recorder& rec, const FrameTargets& t, const FrameReadbacks& r, const vk::Buffer& radiance,
                     const RenderSettings& s, bool hostImage) {
    std::vector<vk::Use> copies;
    const auto copy = [&](const vk::Buffer& from, const vk::Buffer& to) {
        rec.copy(from, to);
        copies.push_back(vk::Use::of(to, vk::use::kHostRead));
    };
    if (s.readBackRadiance) {
        copy(radiance, r.mean);
        copy(t.m2, r.m2);
    }
    if (s.quality != Quality::Raster) copy(t.pathCounters, r.pathCounters);
    if (metersExposure(s)) copy(t.exposure.result, r.exposure);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {s.width, s.height, 1};
    const auto copyImage = [&](const vk::Image& from, const vk::Buffer& to) {
        rec.copy(from, to, std::span(&region, 1));
        copies.push_back(vk::Use::of(to, vk::use::kHostRead));
    };
    if (!hostImage) copyImage(t.display, r.display);
    if (s.readBackGBuffer)
        for (size_t i = 0; i < gpu::kGBufferAttachments; ++i)
            copyImage(t.gbuffer.channels[i], r.gbuffer[i]);
    rec.require(copies);
}

void unpackReadbacks(const FrameReadbacks& r, const RenderSettings& s, bool hostImage, RenderOutput& out) {
    if (!hostImage) {
        out.display = Image8(s.width, s.height);
        std::memcpy(out.display.pixels.data(), r.display.mapped(), out.display.pixels.size());
    }
    if (s.readBackRadiance) {
        out.mean = ImageF(s.width, s.height);
        out.variance = ImageF(s.width, s.height);
        std::memcpy(out.mean.pixels.data(), r.mean.mapped(), out.mean.pixels.size() * sizeof(float));
        const float* m2 = static_cast<const float*>(r.m2.mapped());
        const float toVariance = out.spp > 1 ? 1.0f / float(out.spp - 1) : 0.0f; // unbiased sample variance
        for (size_t i = 0; i < out.variance.pixels.size(); ++i)
            out.variance.pixels[i] = std::max(m2[i], 0.0f) * toVariance;
    }
    if (s.quality != Quality::Raster) {
        const auto* c = static_cast<const gpu::PathCountersGpu*>(r.pathCounters.mapped());
        PathStats& p = out.paths;
        p.paths = uint64_t(s.width) * s.height * out.spp;
        for (size_t i = 0; i < size_t(s.width) * s.height; ++i) {
            p.rays += c[i].rays;
            p.nodeVisits += c[i].nodeVisits;
            p.interactions += c[i].interactions;
            p.rejected += c[i].rejected;
        }
    }
    out.exposure = ExposureReport{};
    if (!isDataView(s.debugView)) out.exposure.ev = s.exposure;
    if (metersExposure(s)) {
        gpu::ExposureGpu e{};
        std::memcpy(&e, r.exposure.mapped(), sizeof(e));
        out.exposure.metered = true;
        out.exposure.meteredEv = e.ev;
        out.exposure.logAverage = e.logAverage;
        out.exposure.pixels = e.pixels;
        if (s.exposureMode == ExposureMode::Auto) out.exposure.ev = e.ev;
    }
    if (s.readBackGBuffer) {
        ImageU32* channels[] = {&out.gbuffer.hit, &out.gbuffer.surface, &out.gbuffer.albedo, &out.gbuffer.emission};
        static_assert(std::size(channels) == gpu::kGBufferAttachments);
        for (size_t i = 0; i < gpu::kGBufferAttachments; ++i) {
            *channels[i] = ImageU32(s.width, s.height);
            std::memcpy(channels[i]->pixels.data(), r.gbuffer[i].mapped(), channels[i]->pixels.size() * 4);
        }
    }
}

} // namespace penumbra::render
