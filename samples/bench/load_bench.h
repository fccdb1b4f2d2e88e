// penumbra-bench load FILE: the cost of getting a glTF scene ready for path tracing on the
// CPU: load and validate, flatten to world triangles, build the BVH, flatten its GPU
// layout; wall-clock times and the process's peak resident memory.
#pragma once

#include <string>

#include "penumbra/error.h"

namespace penumbra::bench {

Result<void> runLoadBench(const std::string& path);

} // namespace penumbra::bench
