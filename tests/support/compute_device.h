// A Vulkan context, allocator and submitter of its own, for tests that run compute kernels
// directly (validation on, PENUMBRA_DEVICE honoured, as everywhere in the tests).
#pragma once

#include <memory>

#include "gpu_test.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/memory.h"

namespace penumbra::test {

struct ComputeDevice {
    std::unique_ptr<vk::Context> ctx;
    std::unique_ptr<vk::MemoryAllocator> alloc;
    vk::Submitter submitter;

    // Null when no device can be made (the test then fails on it).
    static std::unique_ptr<ComputeDevice> create() {
        auto d = std::make_unique<ComputeDevice>();
        auto ctx = vk::Context::create(contextOptions());
        if (!ctx) return nullptr;
        d->ctx = std::move(*ctx);
        d->alloc = std::make_unique<vk::MemoryAllocator>(d->ctx->physicalDevice(), d->ctx->device());
        auto s = vk::Submitter::create(*d->ctx);
        if (!s) return nullptr;
        d->submitter = std::move(*s);
        return d;
    }
};

} // namespace penumbra::test
