// penumbra-viewer: a window onto a Penumbra scene (viewer.h). Bad flags: one line, exit 2.
#include <cstdio>

#include "penumbra/version.h"
#include "viewer.h"

int main(int argc, char** argv) {
    auto options = penumbra::viewer::parseViewerOptions(argc, argv);
    if (!options) {
        std::fprintf(stderr, "penumbra-viewer: %s\n", options.error().message.c_str());
        return 2;
    }
    if (options->render.help) {
        std::fputs(penumbra::viewer::viewerUsage(), stdout);
        return 0;
    }
    if (options->render.version) {
        std::fputs(penumbra::versionReport("penumbra-viewer", options->render.device).c_str(), stdout);
        return 0;
    }
    return penumbra::viewer::runViewer(*options);
}
