// Creates device buffers and fills them from host memory through one staging buffer and
// one submission, then waits for it (the staging buffer dies on return).
#pragma once

#include <span>

#include "vk/commands.h"
#include "vk/resources.h"

namespace penumbra::vk {

class Context;

struct BufferUpload {
    const void* data;
    size_t bytes; // 0 makes a minimal buffer left unwritten (Vulkan has no empty buffers)
    VkBufferUsageFlags usage;
    Buffer* target;
};

// Each target becomes a GpuOnly buffer of its bytes with usage | TRANSFER_DST, holding its
// data and visible to every later command.
Result<void> uploadBuffers(Context& ctx, MemoryAllocator& alloc, Submitter& submitter,
                           std::span<const BufferUpload> parts);

} // namespace penumbra::vk
