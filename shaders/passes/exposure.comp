// Automatic exposure (shared/exposure.h): the log-average luminance of the radiance and its EV,
// in two phases of a fixed-order reduction. Phase 0: one partial sum per workgroup of pixels;
// phase 1: one workgroup sums the partials and writes the result.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/exposure.h"

layout(local_size_x = kExposureGroupSize) in;
layout(scalar, set = 0, binding = kBindExposureRadiance) readonly buffer Radiance { vec4 radiance[]; };
layout(scalar, set = 0, binding = kBindExposurePartials) buffer Partials { ExposurePartialGpu partials[]; };
layout(scalar, set = 0, binding = kBindExposureResult) writeonly buffer Result { ExposureGpu result; };
layout(scalar, push_constant) uniform Push { ExposureParams params; };

shared float sumLogs[kExposureGroupSize];
shared uint counts[kExposureGroupSize];

void main() {
    uint t = gl_LocalInvocationID.x;
    float sumLog = 0.0;
    uint count = 0u;
    if (params.phase == 0u) {
        uint first = gl_WorkGroupID.x * kExposurePixelsPerGroup + t;
        for (uint k = 0u; k < kExposurePixelsPerThread; ++k) {
            uint i = first + k * kExposureGroupSize;
            if (i >= params.pixels) break;
            float y = exposureLuminance(radiance[i].rgb);
            if (isnan(y) || isinf(y)) continue; // a non-finite pixel says nothing of the exposure
            sumLog += log(kExposureEpsilon + max(y, 0.0));
            ++count;
        }
    } else {
        for (uint i = t; i < params.partials; i += kExposureGroupSize) {
            sumLog += partials[i].sumLog;
            count += partials[i].count;
        }
    }
    sumLogs[t] = sumLog;
    counts[t] = count;
    barrier();
    for (uint stride = kExposureGroupSize / 2u; stride > 0u; stride >>= 1u) {
        if (t < stride) {
            sumLogs[t] += sumLogs[t + stride];
            counts[t] += counts[t + stride];
        }
        barrier();
    }
    if (t != 0u) return;
    if (params.phase == 0u) {
        partials[gl_WorkGroupID.x] = ExposurePartialGpu(sumLogs[0], counts[0]);
    } else {
        uint n = counts[0];
        float meanLog = n > 0u ? sumLogs[0] / float(n) : log(kExposureKey); // nothing finite: EV 0
        float ev = n > 0u ? exposureEv(meanLog) : 0.0;
        result = ExposureGpu(ev, exp2(ev), exp(meanLog), n);
    }
}
