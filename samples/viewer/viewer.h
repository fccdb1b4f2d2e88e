// penumbra-viewer's window loop: input, Penumbra's frame into the swapchain image, the
// overlay over it, present; drops, screenshots and the automation the tests drive.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cli_options.h"

namespace penumbra::viewer {

struct ViewerOptions {
    cli::CliOptions render;      // the same options as penumbra-render (scene, environment, settings)
    uint32_t frames = 0;         // --frames N: render N frames, then exit (0: until the window closes)
    std::string screenshot;      // --screenshot FILE.png: written after the last frame (and FILE.exr)
    bool vsync = true;           // --vsync on|off
    uint32_t framesInFlight = 2; // --frames-in-flight 1|2 (raster quality; the others keep 1)
    bool fly = false;            // --fly: start in fly mode
    bool overlay = true;         // --no-overlay hides the panel (Tab toggles it)
    struct At {
        uint32_t frame = 0;
        std::string what; // "WxH" for a resize, a path for a drop
    };
    std::vector<At> resizes;      // --resize-at N:WxH  (automation: resize the window before frame N)
    std::vector<At> drops;        // --drop-at N:FILE   (automation: FILE dropped on the window before frame N)
    std::vector<At> environments; // --env-at N:I,DEG (automation: the environment sliders before frame N)
};

Result<ViewerOptions> parseViewerOptions(int argc, const char* const* argv);
const char* viewerUsage();

// Runs until the window closes or --frames is done; the process exit code.
int runViewer(const ViewerOptions& options);

} // namespace penumbra::viewer
