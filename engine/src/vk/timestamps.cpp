// Timestamp query pool (see timestamps.h).
#include "vk/timestamps.h"

#include <cstring>
#include <utility>

#include "vk/check.h"
#include "vk/context.h"

namespace penumbra::vk {

Result<TimestampQueries> TimestampQueries::create(Context& ctx, uint32_t capacity) {
    TimestampQueries q;
    if (!ctx.timestampsSupported()) return q;
    q.m_device = ctx.device();
    q.m_capacity = capacity;
    q.m_periodNs = ctx.properties().limits.timestampPeriod;
    const uint32_t bits = ctx.timestampValidBits();
    q.m_mask = bits >= 64 ? ~uint64_t(0) : (uint64_t(1) << bits) - 1;
    VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    info.queryType = VK_QUERY_TYPE_TIMESTAMP;
    info.queryCount = capacity;
    PENUMBRA_VK_CHECK(vkCreateQueryPool(q.m_device, &info, nullptr, &q.m_pool));
    return q;
}

TimestampQueries& TimestampQueries::operator=(TimestampQueries&& o) noexcept {
    if (this != &o) {
        std::swap(m_device, o.m_device);
        std::swap(m_pool, o.m_pool);
        std::swap(m_capacity, o.m_capacity);
        std::swap(m_used, o.m_used);
        std::swap(m_periodNs, o.m_periodNs);
        std::swap(m_mask, o.m_mask);
        std::swap(m_spans, o.m_spans);
    }
    return *this;
}

TimestampQueries::~TimestampQueries() {
    if (m_pool) vkDestroyQueryPool(m_device, m_pool, nullptr);
}

void TimestampQueries::reset(VkCommandBuffer cmd) {
    if (!m_pool) return;
    vkCmdResetQueryPool(cmd, m_pool, 0, m_capacity);
    m_used = 0; // results not drained are dropped
    m_spans.clear();
}

void TimestampQueries::begin(VkCommandBuffer cmd, const char* pass) {
    if (!m_pool || m_used + 2 > m_capacity) return;
    m_spans.push_back({pass, m_used});
    vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, m_pool, m_used++);
}

void TimestampQueries::end(VkCommandBuffer cmd) {
    if (!m_pool || m_spans.empty() || m_spans.back().first + 1 != m_used) return;
    vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, m_pool, m_used++);
}

Result<void> TimestampQueries::drain(FrameTimings& out) {
    if (!m_pool || m_used == 0) return {};
    std::vector<uint64_t> ticks(m_used);
    PENUMBRA_VK_CHECK(vkGetQueryPoolResults(m_device, m_pool, 0, m_used, ticks.size() * sizeof(uint64_t), ticks.data(),
                                            sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    const double toMs = m_periodNs * 1e-6;
    for (const Span& s : m_spans) {
        if (s.first + 1 >= m_used) continue; // begin without end
        // Modulo the counter's valid bits: the end may have wrapped past the begin.
        const double ms = double((ticks[s.first + 1] - ticks[s.first]) & m_mask) * toMs;
        PassTiming* t = nullptr;
        for (auto& p : out.passes)
            if (p.name == s.pass) t = &p;
        if (!t) t = &out.passes.emplace_back(PassTiming{s.pass, 0.0, 0});
        t->gpuMs += ms;
        t->count += 1;
        out.gpuTotalMs += ms;
    }
    m_used = 0;
    m_spans.clear();
    return {};
}

} // namespace penumbra::vk
