// Camera: a perspective view with an optional thin lens, in world space (metres).
// Scenes carry their cameras; RenderSettings::view replaces one for a frame (a viewer's
// orbit or fly camera).
#pragma once

#include <string>

#include <glm/glm.hpp>

#include "penumbra/error.h"

namespace penumbra {

// A look-at camera: it sits at position, looks at target, with up as the image's up.
struct Camera {
    std::string name;
    glm::vec3 position{0.0f, 1.0f, 5.0f};
    glm::vec3 target{0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float yFov = 0.8f; // vertical field of view, radians
    float zNear = 0.05f;
    float zFar = 1000.0f;
    float apertureRadius = 0.0f; // thin lens, metres; 0 is a pinhole
    float focusDistance = 5.0f;  // metres along the view direction

    bool operator==(const Camera&) const = default;
};

// Finite values, target apart from position, up not along the view, 0 < yFov < pi,
// 0 < zNear < zFar, aperture >= 0, focus distance > 0. `what` names it in the error.
Result<void> validateCamera(const Camera& camera, const std::string& what);

} // namespace penumbra
