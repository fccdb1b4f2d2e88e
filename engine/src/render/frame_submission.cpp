// A frame's command buffers (frame_submission.h).
#include "render/frame_submission.h"

#include <algorithm>

namespace penumbra::render {

// A command buffer for the next batch, with this batch's timestamp pool reset in it: the pool's
// previous batch (two back) has finished, so it is read first.
Result<VkCommandBuffer> FrameSubmission::beginBatch(vk::TimestampQueries*& timer) {
    auto cmd = m_device.submitter.begin();
    PENUMBRA_TRY(cmd);
    timer = &m_pools[m_batches % 2];
    PENUMBRA_TRY(timer->drain(m_timings));
    timer->reset(*cmd);
    return *cmd;
}

Result<void> FrameSubmission::samples(uint32_t first, uint32_t count, uint32_t step,
                                      const std::function<void(vk::Recorder&, uint32_t, uint32_t)>& perSamples) {
    step = std::max(step, 1u);
    for (uint32_t done = 0; done < count; ++m_batches) {
        vk::TimestampQueries* timer = nullptr;
        auto cmd = beginBatch(timer);
        PENUMBRA_TRY(cmd);
        {
            vk::Recorder rec(m_device.ctx, *cmd, timer);
            const uint32_t start = done;
            for (uint32_t calls = 0; done < count && calls < kSamplesPerSubmit && done - start < kSamplesPerSubmit;
                 ++calls) {
                const uint32_t n = std::min(step, count - done);
                perSamples(rec, first + done, n);
                done += n;
            }
        }
        const uint64_t before = m_submitted;
        PENUMBRA_ASSIGN(m_submitted, m_device.submitter.submit(*cmd));
        PENUMBRA_TRY(m_device.submitter.wait(before)); // at most two in flight
    }
    return {};
}

Result<void> FrameSubmission::finish(const std::function<void(vk::Recorder&)>& record,
                                     std::span<const HostSemaphore> waits, std::span<const HostSemaphore> signals) {
    vk::TimestampQueries* timer = nullptr;
    auto cmd = beginBatch(timer);
    PENUMBRA_TRY(cmd);
    {
        vk::Recorder rec(m_device.ctx, *cmd, timer);
        record(rec);
    }
    auto value = m_device.submitter.submit(*cmd, waits, signals);
    PENUMBRA_TRY(value);
    PENUMBRA_TRY(m_device.submitter.wait(*value));
    for (vk::TimestampQueries& pool : m_pools)
        PENUMBRA_TRY(pool.drain(m_timings)); // everything has finished
    return {};
}

} // namespace penumbra::render
