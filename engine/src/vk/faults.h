// Fault injection for tests of Penumbra's failure paths: the N-th device memory allocation
// from now fails as out of device memory, or the N-th queue submission from now fails as a
// lost device; or the device's texel buffers are taken to hold at most N elements (a limit
// too large to reach with a scene a test can build). Off unless a test arms it (or PENUMBRA_FAULT=alloc:N|device-lost:N is set in
// the environment when the first Context is made: the CLI's tests use that).
#pragma once

#include <atomic>
#include <cstdint>

namespace penumbra::vk {

struct FaultInjection {
    std::atomic<int64_t> allocation{0}; // 0: off; N: the N-th allocation from now fails
    std::atomic<int64_t> submission{0}; // 0: off; N: the N-th submission from now fails
    std::atomic<uint32_t> texelBufferElements{0}; // 0: off; N: maxTexelBufferElements taken as at most N

    // The device's maxTexelBufferElements, or less while a test caps it.
    uint32_t capTexelBufferElements(uint32_t limit) const {
        const uint32_t cap = texelBufferElements.load();
        return cap != 0 && cap < limit ? cap : limit;
    }

    // True when the armed countdown reaches this call (then it is off again).
    static bool strikes(std::atomic<int64_t>& countdown) {
        int64_t n = countdown.load();
        while (n > 0 && !countdown.compare_exchange_weak(n, n - 1)) {
        }
        return n == 1;
    }
    void armFromEnvironment(); // PENUMBRA_FAULT, once per process
};

FaultInjection& faults();

} // namespace penumbra::vk
