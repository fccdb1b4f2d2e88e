// GPU timestamps per pass: begin()/end() around a pass's commands, results summed per
// pass name. Devices without timestamp support record nothing and report zeros.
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

    void reset(VkCommandBuffer cmd);                    // before the first begin() of a frame
    void begin(VkCommandBuffer cmd, const char* pass);  // name must outlive collect()
    void end(VkCommandBuffer cmd);
    // After the GPU finished: per-pass sums and the first-to-last span, in milliseconds.
    Result<void> collect(FrameTimings& out) const;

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
    std::vector<Span> m_spans;
};

} // namespace penumbra::vk
