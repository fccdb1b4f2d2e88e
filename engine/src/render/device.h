// The device objects every GPU build and frame needs, lent together.
#pragma once

#include <functional>

#include "vk/commands.h"
#include "vk/context.h"
#include "vk/memory.h"
#include "vk/recorder.h"

namespace penumbra::render {

struct RenderDevice {
    vk::Context& ctx;
    vk::MemoryAllocator& alloc;
    vk::Submitter& submitter;

    // Records `commands` in a command buffer of their own, submits it and waits for it: a
    // one-time build whose inputs die with the caller.
    Result<void> runAndWait(const std::function<void(vk::Recorder&)>& commands) {
        return vk::recordAndWait(ctx, submitter, commands);
    }
};

} // namespace penumbra::render
