// How a frame's commands reach the device: its samples about kSamplesPerSubmit to a command
// buffer (which bounds one command buffer's length), at most two of the frame's in flight,
// each with its own timestamp pool; then one last command buffer (the resolve), whose
// timeline value complete() waits for. Every pass's GPU time lands in the frame's
// FrameTimings. A frame in flight owns its Pools: the renderer keeps one pair per frame in
// flight.
#pragma once

#include <array>
#include <chrono>
#include <functional>
#include <span>

#include "penumbra/renderer.h"
#include "penumbra/timings.h"
#include "penumbra/vulkan_host.h"
#include "render/device.h"
#include "vk/recorder.h"
#include "vk/timestamps.h"

namespace penumbra::render {

class FrameSubmission {
public:
    static constexpr uint32_t kSamplesPerSubmit = 32;
    // Timestamps for the passes of one command buffer: two per pass, the G-buffer and a
    // shading or path pass per call of at most kSamplesPerSubmit, plus the resolve's.
    static constexpr uint32_t kTimestampsPerPool = 4 * kSamplesPerSubmit + 8;
    using Pools = std::array<vk::TimestampQueries, 2>;

    using Clock = std::chrono::steady_clock;
    // `progress` (may be null or empty) hears of the samples as their command buffers finish
    // (times from `start`, the render call's) and may cancel: samples() then returns its
    // ErrorKind::Cancelled error.
    FrameSubmission(RenderDevice& device, Pools& pools, FrameTimings& timings,
                    const ProgressCallback* progress = nullptr, Clock::time_point start = Clock::now())
        : m_device(device), m_pools(pools), m_timings(timings), m_progress(progress && *progress ? progress : nullptr),
          m_start(start) {}

    // Records perSamples(rec, i, n) for samples first .. first + count - 1 in order, at most
    // `step` at a time (n samples from i), in command buffers of at most kSamplesPerSubmit
    // samples (fewer with a progress callback: about one every kReportMs).
    Result<void> samples(uint32_t first, uint32_t count, uint32_t step,
                         const std::function<void(vk::Recorder&, uint32_t, uint32_t)>& perSamples);
    // Records `record` in one more command buffer, submitted after `waits` and signalling
    // `signals` too; returns its timeline value once it is submitted (complete() waits).
    Result<uint64_t> finish(const std::function<void(vk::Recorder&)>& record, std::span<const HostSemaphore> waits = {},
                            std::span<const HostSemaphore> signals = {});
    // Waits for `value` (finish()'s: the device has then finished every command buffer of the
    // frame), then adds the GPU times of the frame's pools to `timings`.
    static Result<void> complete(RenderDevice& device, Pools& pools, FrameTimings& timings, uint64_t value);

private:
    static constexpr double kReportMs = 250.0; // about how often the progress callback hears
    Result<VkCommandBuffer> beginBatch(vk::TimestampQueries*& timer);
    Result<void> report(uint32_t done, uint32_t total) const;
    RenderDevice& m_device;
    Pools& m_pools;
    FrameTimings& m_timings;
    uint32_t m_batches = 0;   // command buffers submitted; batch b times into pool b % 2
    uint64_t m_submitted = 0; // the timeline value of the last one
    const ProgressCallback* m_progress;
    Clock::time_point m_start;
};

} // namespace penumbra::render
