// The encode pass: linear radiance -> exposure -> tone mapping -> display values in an 8-bit target.
#ifndef PENUMBRA_SHARED_ENCODE_H
#define PENUMBRA_SHARED_ENCODE_H
#include "shared/compat.h"

PENUMBRA_GPU_BEGIN

const uint kBindEncodeRadiance = 0; // uniform texel buffer R32G32B32A32_SFLOAT: linear radiance (mean), row-major
const uint kBindEncodeCounters = 1; // storage buffer PathCountersGpu[] (shared/path_trace.h), read: path-length view
const uint kBindEncodeExposure = 2; // storage buffer ExposureGpu (shared/exposure.h), read: automatic exposure

// Encoding modes, matching penumbra::OutputEncoding.
const uint kEncodeSrgbFramebuffer = 0; // write linear; the _SRGB attachment encodes
const uint kEncodeSrgbExact = 1;       // exact piecewise sRGB in the shader, UNORM attachment
const uint kEncodePow22 = 2;           // rgb = L^(1/2.2), UNORM attachment
const uint kEncodeLinear = 3;          // no encoding, UNORM attachment
// Data shown as it is on an _SRGB attachment (a host's sRGB swapchain): the shader writes the
// sRGB decoding of each value, which the attachment's encoding turns back into the value.
const uint kEncodeLinearOnSrgb = 4;
// Or'ed into a mode: the heat ramp of each pixel's interactions x exposureScale (the
// path-length view, a data view) instead of the radiance.
const uint kEncodeSourcePathLength = 16;
// Or'ed into a mode: the radiance is scaled by the metered ExposureGpu::scale (automatic
// exposure) instead of exposureScale.
const uint kEncodeAutoExposure = 32;

// The push constants; the mode (kEncode*) and the tone mapping (kTonemap*, shared/tonemap.h)
// are specialisation constants (kSpecEncodeMode, kSpecEncodeTonemap): lavapipe runs every
// branch a shader has, so one pipeline with all five tone maps and all four encodings paid
// for all of them at every pixel. 8 bytes.
struct EncodeParams {
    float exposureScale; // 2^EV (unless kEncodeAutoExposure)
    uint width;          // row length of the radiance buffer, pixels
};
PENUMBRA_GPU_SIZE(EncodeParams, 8);

PENUMBRA_GPU_END
#endif
