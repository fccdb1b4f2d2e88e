// Orbit and fly cameras over a penumbra::Camera: mouse and keys move them; each change
// gives a new Camera, which starts Penumbra's progressive accumulation again.
#pragma once

#include <glm/glm.hpp>

#include "penumbra/camera.h"

namespace penumbra::viewer {

// What the input did this frame (the window's, unless the overlay wanted it).
struct CameraInput {
    glm::vec2 rotate{0.0f}; // pixels dragged with the left button (orbit) or right button (fly look)
    glm::vec2 pan{0.0f};    // pixels dragged with the middle button (orbit)
    float zoom = 0.0f;      // scroll steps, positive toward the target
    glm::vec3 move{0.0f};   // fly: right, up, forward in [-1, 1] from WASD, E/Q
    bool fast = false;      // shift held
    float seconds = 0.0f;   // since the last frame
};

class CameraControl {
public:
    enum class Mode { Orbit, Fly };

    // Starts from `camera`; `sceneRadius` scales pan and fly speeds.
    void reset(const Camera& camera, float sceneRadius);
    // Applies the input; true when the camera moved.
    bool update(const CameraInput& input);

    Mode mode() const { return m_mode; }
    void setMode(Mode m); // fly keeps the view; orbit picks a target ahead at the last distance
    const Camera& camera() const { return m_camera; }
    Camera& lens() { return m_camera; } // aperture and focus, changed by the overlay

private:
    void place(); // position from target, distance, yaw and pitch
    Camera m_camera;
    Mode m_mode = Mode::Orbit;
    float m_yaw = 0.0f, m_pitch = 0.0f; // radians: the view direction's azimuth about +Y and elevation
    float m_distance = 1.0f;
    float m_radius = 1.0f;
};

} // namespace penumbra::viewer
