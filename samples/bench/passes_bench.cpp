// penumbra-bench passes (see passes_bench.h).
#include "passes_bench.h"

#include <algorithm>
#include <cstdio>
#include <map>

#include "penumbra/renderer.h"

namespace penumbra::bench {

Result<void> runPassesBench(const PassesBenchOptions& o) {
    auto renderer = Renderer::create({false, o.device});
    PENUMBRA_TRY(renderer);
    auto scene = renderer->prepare(makeDemoScene());
    PENUMBRA_TRY(scene);
    std::printf("penumbra-bench passes: device %s, the demo scene in raster quality, 1 sample per pixel, the "
                "display image read back, fastest of %u frames\n",
                renderer->device().name.c_str(), o.frames);
    const struct { uint32_t w, h; } sizes[] = {{640, 360}, {1280, 720}};
    double frame720 = 0.0;
    for (const auto& size : sizes) {
        RenderSettings s;
        s.width = size.w;
        s.height = size.h;
        s.spp = 1;
        s.readBackRadiance = false; // an interactive frame: the display image only
        FrameTimings best;
        double bestFrame = 1e30;
        for (uint32_t f = 0; f < o.frames; ++f) {
            auto out = renderer->render(*scene, s);
            PENUMBRA_TRY(out);
            const double frame = out->timings.renderMs + out->timings.readbackMs;
            if (frame < bestFrame) bestFrame = frame, best = out->timings;
        }
        std::printf("\n%ux%u: frame %.1f ms (record, submit, passes, wait: %.1f; readback %.1f)\n", size.w, size.h,
                    bestFrame, best.renderMs, best.readbackMs);
        std::printf("  %-12s %10s %6s\n", "pass", "GPU ms", "runs");
        for (const PassTiming& p : best.passes)
            std::printf("  %-12s %10.2f %6u\n", p.name.c_str(), p.gpuMs, p.count);
        std::printf("  %-12s %10.2f\n", "GPU total", best.gpuTotalMs);
        if (size.h == 720) frame720 = bestFrame;
    }
    std::printf("\nScene preparation, once: %.1f ms (upload, lighting cubes); the skybox cube is made by the first "
                "frame of each size.\n",
                scene->prepareMs());
    std::printf("\nTarget: a 1280x720 raster-quality frame under 33 ms: %.1f ms (%s). GPU timestamps on lavapipe "
                "split its threaded work unevenly between passes; the frame time is the wall clock.\n",
                frame720, frame720 < 33.0 ? "met" : "not met");
    return {};
}

} // namespace penumbra::bench
