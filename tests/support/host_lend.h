// A test "host": a vk::Context made as any host would make its device, lent to Penumbra as a
// whole (penumbra/vulkan_host.h). Its validation log outlives a Renderer made on it, so that
// Renderer's destruction is validated too.
#pragma once

#include "penumbra/vulkan_host.h"
#include "vk/context.h"

namespace penumbra::test {

inline HostDevice lend(const vk::Context& ctx) {
    HostDevice h;
    h.instance = ctx.instance();
    h.physicalDevice = ctx.physicalDevice();
    h.device = ctx.device();
    h.queueFamily = ctx.queueFamily();
    h.queue = ctx.queue();
    h.apiVersion = VK_API_VERSION_1_3;
    const HostRequirements need = hostRequirements();
    h.extensions.assign(need.extensions.begin(), need.extensions.end());
    h.features = need.features;
    return h;
}

} // namespace penumbra::test
