// Submission with a timeline semaphore (see commands.h).
#include "vk/commands.h"

#include <utility>

#include "vk/check.h"
#include "vk/context.h"
#include "vk/faults.h"

namespace penumbra::vk {

Result<Submitter> Submitter::create(Context& ctx) {
    Submitter s;
    s.m_ctx = &ctx;
    VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pool.queueFamilyIndex = ctx.queueFamily();
    PENUMBRA_VK_CHECK(vkCreateCommandPool(ctx.device(), &pool, nullptr, &s.m_pool));
    VkSemaphoreTypeCreateInfo type{VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO};
    type.semaphoreType = VK_SEMAPHORE_TYPE_TIMELINE;
    type.initialValue = 0;
    VkSemaphoreCreateInfo sem{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO, &type};
    PENUMBRA_VK_CHECK(vkCreateSemaphore(ctx.device(), &sem, nullptr, &s.m_timeline));
    return s;
}

Submitter& Submitter::operator=(Submitter&& o) noexcept {
    if (this != &o) {
        std::swap(m_ctx, o.m_ctx);
        std::swap(m_pool, o.m_pool);
        std::swap(m_timeline, o.m_timeline);
        std::swap(m_lastSubmitted, o.m_lastSubmitted);
        std::swap(m_slots, o.m_slots);
    }
    return *this;
}

Submitter::~Submitter() {
    if (!m_ctx) return;
    if (m_lastSubmitted) (void)waitIdle();
    if (m_pool) vkDestroyCommandPool(m_ctx->device(), m_pool, nullptr); // frees its command buffers
    if (m_timeline) vkDestroySemaphore(m_ctx->device(), m_timeline, nullptr);
}

uint64_t Submitter::completedValue() const {
    uint64_t v = 0;
    if (vkGetSemaphoreCounterValue(m_ctx->device(), m_timeline, &v) == VK_ERROR_DEVICE_LOST) m_ctx->markLost();
    return v;
}

Result<VkCommandBuffer> Submitter::begin() {
    const uint64_t done = completedValue();
    Slot* slot = nullptr;
    for (auto& s : m_slots)
        if (s.value <= done) {
            slot = &s;
            break;
        }
    if (!slot) {
        VkCommandBufferAllocateInfo info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        info.commandPool = m_pool;
        info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        info.commandBufferCount = 1;
        Slot s;
        PENUMBRA_VK_CHECK(vkAllocateCommandBuffers(m_ctx->device(), &info, &s.cmd));
        m_slots.push_back(s);
        slot = &m_slots.back();
    }
    slot->value = UINT64_MAX; // in use until submitted
    PENUMBRA_VK_CHECK(vkResetCommandBuffer(slot->cmd, 0));
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    PENUMBRA_VK_CHECK(vkBeginCommandBuffer(slot->cmd, &begin));
    return slot->cmd;
}

Result<uint64_t> Submitter::submit(VkCommandBuffer cmd, std::span<const HostSemaphore> waits,
                                   std::span<const HostSemaphore> signals) {
    PENUMBRA_VK_CHECK(vkEndCommandBuffer(cmd));
    const uint64_t value = m_lastSubmitted + 1;
    VkCommandBufferSubmitInfo cmdInfo{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cmdInfo.commandBuffer = cmd;
    auto info = [](VkSemaphore semaphore, uint64_t v, VkPipelineStageFlags2 stages) {
        VkSemaphoreSubmitInfo i{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
        i.semaphore = semaphore;
        i.value = v;
        i.stageMask = stages;
        return i;
    };
    std::vector<VkSemaphoreSubmitInfo> waitInfos,
        signalInfos{info(m_timeline, value, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT)};
    for (const HostSemaphore& w : waits)
        waitInfos.push_back(info(w.semaphore, w.value, w.stages));
    for (const HostSemaphore& h : signals)
        signalInfos.push_back(info(h.semaphore, h.value, h.stages));
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.waitSemaphoreInfoCount = uint32_t(waitInfos.size());
    submit.pWaitSemaphoreInfos = waitInfos.data();
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &cmdInfo;
    submit.signalSemaphoreInfoCount = uint32_t(signalInfos.size());
    submit.pSignalSemaphoreInfos = signalInfos.data();
    const VkResult r = FaultInjection::strikes(faults().submission)
                           ? VK_ERROR_DEVICE_LOST // injected (tests only)
                           : vkQueueSubmit2(m_ctx->queue(), 1, &submit, VK_NULL_HANDLE);
    if (r == VK_ERROR_DEVICE_LOST) m_ctx->markLost();
    if (r < 0) return vkError(r, "vkQueueSubmit2", __FILE__, __LINE__);
    m_lastSubmitted = value;
    for (auto& s : m_slots)
        if (s.cmd == cmd) s.value = value;
    return value;
}

Result<void> Submitter::submitAndWait(VkCommandBuffer cmd) {
    auto value = submit(cmd);
    PENUMBRA_TRY(value);
    return wait(*value);
}

Result<void> Submitter::wait(uint64_t value, uint64_t timeoutNs) {
    if (value == 0) return {};
    VkSemaphoreWaitInfo info{VK_STRUCTURE_TYPE_SEMAPHORE_WAIT_INFO};
    info.semaphoreCount = 1;
    info.pSemaphores = &m_timeline;
    info.pValues = &value;
    // Waits for real even after a loss (a lost device answers at once): an injected loss must
    // not let work in flight outlive what it uses.
    VkResult r = vkWaitSemaphores(m_ctx->device(), &info, timeoutNs);
    if (r == VK_TIMEOUT) return renderFailure("the GPU did not finish its work within the time limit (hang?)");
    if (r == VK_ERROR_DEVICE_LOST) m_ctx->markLost();
    if (r < 0) return vkError(r, "vkWaitSemaphores", __FILE__, __LINE__);
    return {};
}

} // namespace penumbra::vk
