// Command recording and submission on the context's queue. Every submission signals the
// next value of one timeline semaphore; waiting for a value is waiting for that work.
// Command buffers are recycled once the timeline has passed their value.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <vulkan/vulkan.h>

#include "penumbra/error.h"
#include "penumbra/vulkan_host.h"

namespace penumbra::vk {

class Context;

class Submitter {
public:
    static constexpr uint64_t kDefaultTimeoutNs = 600ull * 1000 * 1000 * 1000; // 10 minutes: then report a hang

    Submitter() = default;
    static Result<Submitter> create(Context& ctx);
    ~Submitter();
    Submitter(Submitter&& o) noexcept { *this = std::move(o); }
    Submitter& operator=(Submitter&& o) noexcept;
    Submitter(const Submitter&) = delete;
    Submitter& operator=(const Submitter&) = delete;

    // A command buffer in the recording state.
    Result<VkCommandBuffer> begin();
    // Ends and submits `cmd`, after `waits` and signalling `signals` besides the timeline;
    // returns the timeline value its completion signals.
    Result<uint64_t> submit(VkCommandBuffer cmd, std::span<const HostSemaphore> waits = {},
                            std::span<const HostSemaphore> signals = {});
    Result<void> wait(uint64_t value, uint64_t timeoutNs = kDefaultTimeoutNs);
    // submit(cmd), then wait for it: for uploads whose staging memory dies with the caller.
    Result<void> submitAndWait(VkCommandBuffer cmd);
    Result<void> waitIdle() { return wait(m_lastSubmitted); }
    uint64_t completedValue() const; // marks the context lost when the device says so
    VkSemaphore timeline() const { return m_timeline; }

private:
    struct Slot {
        VkCommandBuffer cmd = VK_NULL_HANDLE;
        uint64_t value = 0; // timeline value that marks it reusable
    };
    Context* m_ctx = nullptr;
    VkCommandPool m_pool = VK_NULL_HANDLE;
    VkSemaphore m_timeline = VK_NULL_HANDLE;
    uint64_t m_lastSubmitted = 0;
    std::vector<Slot> m_slots;
};

} // namespace penumbra::vk
