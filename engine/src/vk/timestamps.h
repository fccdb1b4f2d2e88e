// GPU timestamps per pass: begin()/end() around a pass's commands, results summed per
// pass name. A pool covers one command buffer: reset() it there, and drain() it on the
// host once that command buffer has finished. Devices without timestamp support record
// nothing and report zeros.
#pragma once

#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "penumbra/error.h"
#include "penumbra/timings.h"

namespace penumbra::vk {

class Context;

class TimestampQueries {
public:
    TimestampQueries() = default;
    static Result<TimestampQueries> create(Context& ctx, uint32_t capacity);
    ~TimestampQueries();
    TimestampQueries(TimestampQueries&& o) noexcept { *this = std::move(o); }
    TimestampQueries& operator=(TimestampQueries&& o) noexcept;
    TimestampQueries(const TimestampQueries&) = delete;
    TimestampQueries& operator=(const TimestampQueries&) = delete;

    void reset(VkCommandBuffer cmd);                   // before the first begin() in a command buffer
    void begin(VkCommandBuffer cmd, const char* pass); // `pass` must outlive drain(); no-op when full
    void end(VkCommandBuffer cmd);
    // After the command buffer finished: adds the per-pass times to `out` and empties the pool.
    Result<void> drain(FrameTimings& out);

private:
    struct Span {
        const char* pass;
        uint32_t first;
    };
    VkDevice m_device = VK_NULL_HANDLE;
    VkQueryPool m_pool = VK_NULL_HANDLE;
    uint32_t m_capacity = 0;
    uint32_t m_used = 0;
    double m_periodNs = 1.0;
    uint64_t m_mask = ~uint64_t(0); // timestampValidBits: a span across a wrap of the counter stays right
    std::vector<Span> m_spans;
};

} // namespace penumbra::vk
