// Multiple importance sampling (docs/techniques.md, section 3.5): the power heuristic with
// exponent 2, the lecture's Mis2, weighting a sample of one strategy (pdf a) against another
// (pdf b) that could have produced the same direction. Shared by the path tracer and the CPU
// tests.
#ifndef PENUMBRA_SHARED_MIS_H
#define PENUMBRA_SHARED_MIS_H
#include "shared/compat.h"

PENUMBRA_GPU_BEGIN

// a^2 / (a^2 + b^2); 1 where only a can sample (b = 0), 0 where a cannot. The ratio form
// keeps it finite for pdfs up to the float maximum (a delta light's "infinite" pdf is
// handled by the caller, which does not weight it).
PENUMBRA_FN float powerHeuristic(float a, float b) {
    if (!(a > 0.0f)) return 0.0f;
    if (!(b > 0.0f)) return 1.0f;
    float r = b / a;
    return 1.0f / (1.0f + r * r);
}

PENUMBRA_GPU_END
#endif
