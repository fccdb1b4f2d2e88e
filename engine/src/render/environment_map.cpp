// Environment uniforms and the lat-long texture upload.
#include "render/environment_map.h"

#include <cmath>
#include <utility>

#include "scene/environment.h"
#include "vk/check.h"
#include "vk/context.h"
#include "vk/recorder.h"

namespace penumbra::render {

gpu::EnvironmentGpu environmentUniforms(const Environment& env) {
    gpu::EnvironmentGpu g{};
    g.kind = uint32_t(env.kind);
    g.color = env.color;
    g.intensity = env.intensity;
    const float a = glm::radians(env.rotationDegrees);
    g.cosRotation = std::cos(a);
    g.sinRotation = std::sin(a);
    if (env.kind == EnvironmentKind::Sky) g.sky = makeSkyGpu(env.sky);
    if (env.kind == EnvironmentKind::LatLong && !env.map) g.kind = gpu::kEnvironmentNone;
    return g;
}

Result<EnvironmentMap> EnvironmentMap::upload(vk::Context& ctx, vk::MemoryAllocator& alloc, vk::Submitter& submitter,
                                              const Environment& env) {
    EnvironmentMap m;
    m.m_device = ctx.device();
    const bool hasMap = env.kind == EnvironmentKind::LatLong && env.map && env.map->pixelCount() > 0;
    static const ImageF kPlaceholder = [] {
        ImageF p(1, 1);
        p.pixels = {0, 0, 0, 1};
        return p;
    }();
    const ImageF& image = hasMap ? *env.map : kPlaceholder;
    const uint32_t maxSide = ctx.properties().limits.maxImageDimension2D;
    if (image.width > maxSide || image.height > maxSide)
        return unsupported(env.source + ": environment map " + std::to_string(image.width) + "x" +
                           std::to_string(image.height) + " exceeds the device's maxImageDimension2D of " +
                           std::to_string(maxSide));
    vk::ImageDesc desc{image.width, image.height, VK_FORMAT_R32G32B32A32_SFLOAT,
                       VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT};
    PENUMBRA_ASSIGN(m.m_image, vk::Image::create(ctx.device(), alloc, desc));
    const VkDeviceSize bytes = image.pixels.size() * sizeof(float);
    auto staging =
        vk::Buffer::create(ctx.device(), alloc, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUsage::Upload);
    PENUMBRA_TRY(staging);
    staging->upload(image.pixels.data(), bytes);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {image.width, image.height, 1};
    PENUMBRA_TRY(vk::recordAndWait(ctx, submitter, [&](vk::Recorder& rec) { // the staging buffer dies with this scope
        rec.copy(*staging, m.m_image, std::span(&region, 1), true);
        rec.require(vk::Use::of(m.m_image, vk::use::kSampled));
    }));

    VkSamplerCreateInfo s{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    s.magFilter = s.minFilter = VK_FILTER_LINEAR;
    s.addressModeU = VK_SAMPLER_ADDRESS_MODE_REPEAT;        // azimuth wraps across the seam
    s.addressModeV = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE; // the poles clamp
    s.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    PENUMBRA_VK_CHECK(vkCreateSampler(ctx.device(), &s, nullptr, &m.m_sampler));
    return m;
}

EnvironmentMap& EnvironmentMap::operator=(EnvironmentMap&& o) noexcept {
    if (this != &o) {
        std::swap(m_device, o.m_device);
        std::swap(m_image, o.m_image);
        std::swap(m_sampler, o.m_sampler);
    }
    return *this;
}

EnvironmentMap::~EnvironmentMap() {
    if (m_sampler) vkDestroySampler(m_device, m_sampler, nullptr);
}

Result<EnvironmentCube> EnvironmentCube::create(vk::Context& ctx, vk::MemoryAllocator& alloc, uint32_t faceSize) {
    EnvironmentCube c;
    c.m_device = ctx.device();
    uint32_t levels = 1;
    while ((faceSize >> levels) > 0)
        ++levels;
    vk::ImageDesc desc{faceSize, faceSize, kFormat,
                       VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT};
    desc.layers = 6;
    desc.levels = levels;
    desc.cube = true;
    PENUMBRA_ASSIGN(c.m_image, vk::Image::create(ctx.device(), alloc, desc));
    for (uint32_t l = 0; l < levels; ++l) {
        auto v = c.m_image.createLevelView(l);
        PENUMBRA_TRY(v);
        c.m_levels.push_back(*v);
    }
    VkSamplerCreateInfo s{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    s.magFilter = s.minFilter = VK_FILTER_LINEAR;
    s.mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR;
    s.addressModeU = s.addressModeV = s.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    s.maxLod = float(levels - 1);
    PENUMBRA_VK_CHECK(vkCreateSampler(ctx.device(), &s, nullptr, &c.m_sampler));
    return c;
}

EnvironmentCube& EnvironmentCube::operator=(EnvironmentCube&& o) noexcept {
    if (this != &o) {
        std::swap(m_device, o.m_device);
        std::swap(m_image, o.m_image);
        std::swap(m_levels, o.m_levels);
        std::swap(m_sampler, o.m_sampler);
    }
    return *this;
}

EnvironmentCube::~EnvironmentCube() {
    for (VkImageView v : m_levels)
        vkDestroyImageView(m_device, v, nullptr);
    if (m_sampler) vkDestroySampler(m_device, m_sampler, nullptr);
}

} // namespace penumbra::render
