// A Vulkan context, allocator and submitter of its own, for tests that run compute kernels
// directly (validation on, PENUMBRA_DEVICE honoured, as everywhere in the tests).
#pragma once

#include <cstring>
#include <memory>
#include <vector>

#include "gpu_test.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/memory.h"
#include "vk/pipeline.h"
#include "vk/recorder.h"
#include "vk/resources.h"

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

    // Runs a check kernel over `items` in place: binding 0 is a storage buffer holding them,
    // the push constant their count, 64 invocations a group, one item each. With `table`,
    // binding 1 is a storage buffer holding it (read-only data the kernel looks things up in).
    template <typename T, typename U = uint32_t>
    Result<void> runInPlace(vk::SpirvCode kernel, std::vector<T>& items, const std::vector<U>* table = nullptr) {
        const VkShaderStageFlags stage = VK_SHADER_STAGE_COMPUTE_BIT;
        const vk::BindingDesc bindings[] = {{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, stage},
                                            {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, stage}};
        auto pipeline = vk::Pipeline::compute(*ctx, kernel, std::span(bindings, table ? 2 : 1), sizeof(uint32_t));
        PENUMBRA_TRY(pipeline);
        const size_t bytes = items.size() * sizeof(T);
        auto buffer = vk::Buffer::create(ctx->device(), *alloc, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                         vk::MemoryUsage::Readback);
        PENUMBRA_TRY(buffer);
        buffer->upload(items.data(), bytes);
        vk::Buffer tableBuffer;
        if (table) {
            auto b = vk::Buffer::create(ctx->device(), *alloc, table->size() * sizeof(U),
                                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUsage::Readback);
            PENUMBRA_TRY(b);
            b->upload(table->data(), table->size() * sizeof(U));
            tableBuffer = std::move(*b);
        }
        const uint32_t count = uint32_t(items.size());
        vk::Bindings b;
        b.storageBuffer(0, *buffer, vk::use::kComputeReadWrite);
        if (table) b.storageBuffer(1, tableBuffer, vk::use::kComputeRead);
        PENUMBRA_TRY(vk::recordAndWait(*ctx, submitter, [&](vk::Recorder& rec) {
            rec.dispatch(*pipeline, count, b, {(count + 63) / 64, 1, 1});
            rec.require(vk::Use::of(*buffer, vk::use::kHostRead));
        }));
        std::memcpy(items.data(), buffer->mapped(), bytes);
        return {};
    }
};

} // namespace penumbra::test
