// Automatic exposure (RenderSettings::exposureMode, docs/techniques.md section 1.4): the
// log-average luminance of the frame's linear radiance, Lavg = exp(mean(ln(eps + Y))) over its
// finite pixels, reduced on the device (passes/exposure.comp), and the EV that maps it to
// middle grey, log2(key / Lavg), clamped. The encode pass reads the result (automatic mode);
// the host gets a copy (RenderOutput::exposure).
#ifndef PENUMBRA_SHARED_EXPOSURE_H
#define PENUMBRA_SHARED_EXPOSURE_H
#include "shared/compat.h"

PENUMBRA_GPU_BEGIN

const uint kBindExposureRadiance = 0; // storage buffer vec4[], read: linear radiance, one per pixel
const uint kBindExposurePartials = 1; // storage buffer ExposurePartialGpu[]: phase 0 writes, phase 1 reads
const uint kBindExposureResult = 2;   // storage buffer ExposureGpu: phase 1 writes

// Phase 0: each workgroup sums ln(eps + Y) over its run of kExposurePixelsPerGroup pixels
// (each thread kExposurePixelsPerThread of them, kExposureGroupSize apart), then halves the
// sums in shared memory; phase 1: one workgroup sums the partials the same way. The order of
// every addition is fixed, so the result repeats to the bit.
const uint kExposureGroupSize = 256u;
const uint kExposurePixelsPerThread = 32u;
const uint kExposurePixelsPerGroup = 8192u; // kExposureGroupSize x kExposurePixelsPerThread

const float kExposureKey = 0.18f;     // middle grey: where the log-average lands
const float kExposureEpsilon = 1e-4f; // added to Y before the log, so black pixels count as 1e-4
const float kExposureMinEv = -16.0f;  // the metered EV is clamped to this range
const float kExposureMaxEv = 16.0f;

// 8 bytes: one workgroup's sum and how many finite pixels it had.
struct ExposurePartialGpu {
    float sumLog; // sum of ln(eps + max(Y, 0))
    uint count;   // pixels whose Y is finite
};
PENUMBRA_GPU_SIZE(ExposurePartialGpu, 8);

// 16 bytes.
struct ExposureParams {
    uint pixels;   // in the radiance buffer
    uint partials; // workgroups of phase 0: ceil(pixels / kExposurePixelsPerGroup)
    uint phase;    // 0 or 1
    uint pad0;
};
PENUMBRA_GPU_SIZE(ExposureParams, 16);

// 16 bytes: the metered exposure.
struct ExposureGpu {
    float ev;         // log2(key / logAverage), clamped to [kExposureMinEv, kExposureMaxEv]; 0 without finite pixels
    float scale;      // 2^ev: what the encode pass multiplies radiance by
    float logAverage; // Lavg, the geometric mean of eps + Y
    uint pixels;      // how many pixels were finite (the rest were left out)
};
PENUMBRA_GPU_SIZE(ExposureGpu, 16);

// The luminance Y of linear Rec. 709 radiance (ITU-R BT.709).
PENUMBRA_FN float exposureLuminance(vec3 c) {
    return dot(c, vec3(0.2126f, 0.7152f, 0.0722f));
}

// The EV for a mean of ln(eps + Y): log2(key) - mean / ln 2, clamped.
PENUMBRA_FN float exposureEv(float meanLog) {
    return clamp(log2(kExposureKey) - meanLog * 1.44269504f, kExposureMinEv, kExposureMaxEv);
}

PENUMBRA_GPU_END
#endif
