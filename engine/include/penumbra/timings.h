// FrameTimings: what a render cost, per pass on the GPU (timestamp queries) and per phase
// on the CPU (steady clock), in milliseconds.
#pragma once

#include <string>
#include <vector>

namespace penumbra {

struct PassTiming {
    std::string name;
    double gpuMs = 0.0; // summed over all dispatches/draws of this pass in the frame
    unsigned count = 0; // how many times the pass ran (e.g. once per sample)
};

struct FrameTimings {
    std::vector<PassTiming> passes;
    double gpuTotalMs = 0.0; // sum over passes: GPU time spent in passes
    double uploadMs = 0.0;   // CPU: scene upload and environment cubes, with the waits (rendering a
                             // PreparedScene: the skybox cube, when this frame's size needs a new one)
    double renderMs = 0.0;   // CPU: record, submit and wait for the passes
    double readbackMs = 0.0; // CPU: copy results to host images
};

} // namespace penumbra
