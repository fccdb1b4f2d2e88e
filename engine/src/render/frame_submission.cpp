// A frame's command buffers (frame_submission.h).
#include "render/frame_submission.h"

#include <algorithm>
#include <string>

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
    // With a progress callback, command buffers start at one sample and grow or shrink so
    // that one finishes about every kReportMs (the callback hears of each); else
    // kSamplesPerSubmit samples each.
    uint32_t budget = m_progress ? 1 : kSamplesPerSubmit;
    uint32_t previousEnd = 0; // samples done once the previous command buffer has finished
    auto lastReport = Clock::now();
    for (uint32_t done = 0; done < count; ++m_batches) {
        vk::TimestampQueries* timer = nullptr;
        auto cmd = beginBatch(timer);
        PENUMBRA_TRY(cmd);
        {
            vk::Recorder rec(m_device.ctx, *cmd, timer);
            const uint32_t start = done;
            for (uint32_t calls = 0; done < count && calls < kSamplesPerSubmit && done - start < budget; ++calls) {
                const uint32_t n = std::min({step, count - done, std::max(budget - (done - start), 1u)});
                perSamples(rec, first + done, n);
                done += n;
            }
        }
        const uint64_t before = m_submitted;
        PENUMBRA_ASSIGN(m_submitted, m_device.submitter.submit(*cmd));
        PENUMBRA_TRY(m_device.submitter.wait(before)); // at most two in flight
        if (m_progress && before != 0) {
            const double ms = std::chrono::duration<double, std::milli>(Clock::now() - lastReport).count();
            lastReport = Clock::now();
            if (ms < kReportMs / 2) budget = std::min(2 * budget, kSamplesPerSubmit);
            if (ms > kReportMs * 2) budget = std::max(budget / 2, 1u);
            PENUMBRA_TRY(report(previousEnd, count));
        }
        previousEnd = done;
    }
    if (m_progress) {
        PENUMBRA_TRY(m_device.submitter.wait(m_submitted));
        PENUMBRA_TRY(report(count, count));
    }
    return {};
}

Result<void> FrameSubmission::report(uint32_t done, uint32_t total) const {
    const RenderProgress p{done, total, std::chrono::duration<double, std::milli>(Clock::now() - m_start).count()};
    if (!(*m_progress)(p))
        return cancelled("cancelled by the caller after " + std::to_string(done) + " of " + std::to_string(total) +
                         " samples");
    return {};
}

Result<uint64_t> FrameSubmission::finish(const std::function<void(vk::Recorder&)>& record,
                                         std::span<const HostSemaphore> waits, std::span<const HostSemaphore> signals) {
    vk::TimestampQueries* timer = nullptr;
    auto cmd = beginBatch(timer);
    PENUMBRA_TRY(cmd);
    {
        vk::Recorder rec(m_device.ctx, *cmd, timer);
        record(rec);
    }
    return m_device.submitter.submit(*cmd, waits, signals);
}

Result<void> FrameSubmission::complete(RenderDevice& device, Pools& pools, FrameTimings& timings, uint64_t value) {
    PENUMBRA_TRY(device.submitter.wait(value));
    for (vk::TimestampQueries& pool : pools)
        PENUMBRA_TRY(pool.drain(timings)); // everything has finished
    return {};
}

} // namespace penumbra::render
