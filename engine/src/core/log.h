// Logging: one line per message on stderr, prefixed "penumbra: ". Kept tiny on purpose;
// hosts that embed Penumbra see messages only through Results and this stream.
#pragma once

#include <cstdio>
#include <string_view>

namespace penumbra::log {

inline void warn(std::string_view msg) {
    std::fprintf(stderr, "penumbra: warning: %.*s\n", int(msg.size()), msg.data());
}
inline void info(std::string_view msg) {
    std::fprintf(stderr, "penumbra: %.*s\n", int(msg.size()), msg.data());
}

} // namespace penumbra::log
