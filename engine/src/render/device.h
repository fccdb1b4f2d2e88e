// The device objects every GPU build and frame needs, lent together.
#pragma once

#include "vk/commands.h"
#include "vk/context.h"
#include "vk/memory.h"

namespace penumbra::render {

struct RenderDevice {
    vk::Context& ctx;
    vk::MemoryAllocator& alloc;
    vk::Submitter& submitter;
};

} // namespace penumbra::render
