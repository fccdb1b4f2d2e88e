// A frame's command buffers (frame_submission.h).
#include "render/frame_submission.h"

#include <algorithm>

namespace penumbra::render {

Result<void> FrameSubmission::samples(uint32_t first, uint32_t count,
                                      const std::function<void(vk::Recorder&, uint32_t)>& perSample) {
    for (uint32_t done = 0; done < count; done += kSamplesPerSubmit, ++m_batches) {
        auto cmd = m_device.submitter.begin();
        PENUMBRA_TRY(cmd);
        // This pool's previous batch (two back) has finished: read it, then reuse it.
        vk::TimestampQueries& timer = m_pools[m_batches % 2];
        PENUMBRA_TRY(timer.drain(m_timings));
        timer.reset(*cmd);
        {
            vk::Recorder rec(m_device.ctx, *cmd, &timer);
            for (uint32_t i = done; i < std::min(count, done + kSamplesPerSubmit); ++i)
                perSample(rec, first + i);
        }
        const uint64_t before = m_submitted;
        PENUMBRA_ASSIGN(m_submitted, m_device.submitter.submit(*cmd));
        PENUMBRA_TRY(m_device.submitter.wait(before)); // at most two in flight
    }
    return {};
}

Result<void> FrameSubmission::finish(const std::function<void(vk::Recorder&)>& record,
                                     std::span<const HostSemaphore> waits, std::span<const HostSemaphore> signals) {
    auto cmd = m_device.submitter.begin();
    PENUMBRA_TRY(cmd);
    vk::TimestampQueries& timer = m_pools[m_batches % 2]; // its last batch has finished
    PENUMBRA_TRY(timer.drain(m_timings));
    timer.reset(*cmd);
    {
        vk::Recorder rec(m_device.ctx, *cmd, &timer);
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
