// The viewer's Dear ImGui panel: every setting a person exploring a scene changes, what the
// last frame simulated (the FeatureSet and its reasons) and what it cost.
#pragma once

#include <deque>
#include <string>

#include "penumbra/renderer.h"
#include "penumbra/settings.h"

namespace penumbra::viewer {

class CameraControl;

// What the panel shows and edits. Settings are edited in place.
struct OverlayState {
    RenderSettings* settings = nullptr;
    CameraControl* camera = nullptr;
    float envIntensity = 1.0f, envRotation = 0.0f; // the scene's environment (re-prepared when changed)
    bool hasEnvironment = false;
    // The last frame.
    const RenderOutput* last = nullptr;
    std::string lastError;
    uint32_t width = 0, height = 0;
    std::string device, sceneName, swapchainFormat, presentMode;
    double frameMs = 0.0, renderMs = 0.0; // averages over recent frames: the whole loop, Penumbra's call
    bool vsync = true;
    // Automatic exposure that adapts over frames: each frame is metered and the exposure moves
    // toward the metered EV (exponential smoothing, time constant adaptSeconds).
    bool adaptExposure = false;
    float adaptSeconds = 0.5f;
    std::deque<std::string>* messages = nullptr; // load errors and notes, newest last
};

// What the person asked for this frame besides edited settings.
struct OverlayActions {
    bool environmentChanged = false; // intensity or rotation: the render settings take them (no preparation)
    bool vsyncChanged = false;
    bool screenshot = false;
    bool frameScene = false;
};

OverlayActions drawOverlay(OverlayState& state);

} // namespace penumbra::viewer
