// Wavefront path tracer, escape kernel: paths whose ray left the scene see the environment:
// the full one for camera rays, the lighting one after a bounce (a sun that a directional
// light stands for is not counted twice), weighted against the light sample that could have
// found the same direction by the power heuristic (shared/mis.h), or counted one way only
// (kSampling).
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/wavefront.h"
#define PENUMBRA_PATH_PARAMS WavefrontParams
#include "lib/path.glsl"
#include "lib/wavefront.glsl"

void main() {
    loadPathUniforms();
    uint count = headsB[kWfQueueEscape].count;
    wfCount(kWfKernelEscape, count, 1u);
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    uint p = wfQueued(kWfEntryEscape, i);
    vec3 dir = wfRayDir(p);
    vec3 radiance = wfRadiance(p);
    if (params.depth == 0u) {
        radiance += environmentRadianceOf(environment, dir);
    } else {
        vec4 throughput = wfThroughput(p);
        bool lastDelta = (wfPathCounts(p).w & kWfFlagDelta) != 0u;
        const bool envLight = kEnvSampling != kEnvSamplingNone;
        float weight = 1.0;
        if (envLight && kSampling == kSamplingNee && !lastDelta) weight = 0.0;
        if (envLight && kSampling == kSamplingMis && !lastDelta) weight = powerHeuristic(throughput.w, lightingPdf(dir));
        radiance += throughput.xyz * environmentRadianceOf(lighting, dir) * weight;
    }
    wfSetRadiance(p, radiance);
}
