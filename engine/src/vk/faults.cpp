// Fault injection (faults.h).
#include "vk/faults.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace penumbra::vk {

FaultInjection& faults() {
    static FaultInjection f;
    return f;
}

void FaultInjection::armFromEnvironment() {
    static std::once_flag once;
    std::call_once(once, [this] {
        const char* v = std::getenv("PENUMBRA_FAULT");
        if (!v || !*v) return;
        const char* colon = std::strchr(v, ':');
        const long long n = colon ? std::atoll(colon + 1) : 0;
        if (n > 0 && std::strncmp(v, "alloc:", 6) == 0)
            allocation = n;
        else if (n > 0 && std::strncmp(v, "device-lost:", 12) == 0)
            submission = n;
        else
            std::fprintf(stderr, "penumbra: warning: PENUMBRA_FAULT='%s' is not alloc:N or device-lost:N; ignored\n",
                         v);
    });
}

} // namespace penumbra::vk
