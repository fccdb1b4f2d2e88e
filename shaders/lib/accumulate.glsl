// Folding one sample into a pixel's running mean and M2 with Welford's update, which stays
// accurate for thousands of samples where sum / sum-of-squares would cancel; the per-pixel
// sample variance follows as M2 / (n - 1). The including shader declares `means` and `m2s`
// (vec4[], one per pixel, row-major), storage buffers that this code writes, and `meanTexels`
// and `m2Texels`, R32G32B32A32_SFLOAT texel views of the same buffers, through which it reads
// them: on lavapipe a storage-buffer store costs less than a storage-image or storage-texel-
// buffer store, while a storage-buffer load at per-lane addresses costs many times a texel
// fetch (docs/techniques.md 5.12). A dispatch so reads what the dispatches before it left.
#ifndef PENUMBRA_LIB_ACCUMULATE_GLSL
#define PENUMBRA_LIB_ACCUMULATE_GLSL

vec4 loadMean(uint pixel) {
    return texelFetch(meanTexels, int(pixel));
}
vec4 loadM2(uint pixel) {
    return texelFetch(m2Texels, int(pixel));
}

// Sample `sampleIndex` (0 for the first: the mean is the sample, M2 zero) folded into a mean
// and M2 held in registers.
void welfordUpdate(inout vec4 mean, inout vec4 m2, uint sampleIndex, vec4 x) {
    if (sampleIndex == 0u) {
        mean = x;
        m2 = vec4(0.0);
    } else {
        vec4 delta = x - mean;
        mean += delta / float(sampleIndex + 1u);
        m2 = m2 + delta * (x - mean);
    }
}

// The first sample (index 0): the mean is the sample, M2 zero; nothing is read.
void accumulateFirst(uint pixel, vec4 x) {
    means[pixel] = x;
    m2s[pixel] = vec4(0.0);
}

// A later sample, sampleIndex > 0.
void accumulateNext(uint pixel, uint sampleIndex, vec4 x) {
    vec4 mean = loadMean(pixel), m2 = loadM2(pixel);
    welfordUpdate(mean, m2, sampleIndex, x);
    means[pixel] = mean;
    m2s[pixel] = m2;
}

void accumulateSample(uint pixel, uint sampleIndex, vec4 x) {
    if (sampleIndex == 0u) accumulateFirst(pixel, x);
    else accumulateNext(pixel, sampleIndex, x);
}

#endif
