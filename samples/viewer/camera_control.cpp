// Orbit and fly cameras (camera_control.h).
#include "camera_control.h"

#include <algorithm>
#include <cmath>

namespace penumbra::viewer {

namespace {
constexpr float kRadiansPerPixel = 0.005f;
constexpr float kPitchLimit = 1.55f; // just short of straight up or down: up stays usable

glm::vec3 direction(float yaw, float pitch) {
    return {std::cos(pitch) * std::sin(yaw), std::sin(pitch), -std::cos(pitch) * std::cos(yaw)};
}
} // namespace

void CameraControl::reset(const Camera& camera, float sceneRadius) {
    m_camera = camera; // as it is until the first move (then its up becomes +Y: the controls turn about it)
    m_radius = std::max(sceneRadius, 1e-3f);
    const glm::vec3 view = camera.target - camera.position;
    m_distance = std::max(glm::length(view), 1e-4f);
    const glm::vec3 d = view / m_distance;
    m_pitch = std::asin(std::clamp(d.y, -1.0f, 1.0f));
    m_yaw = std::atan2(d.x, -d.z);
}

void CameraControl::setMode(Mode m) {
    m_mode = m;
    if (m == Mode::Orbit) m_camera.target = m_camera.position + direction(m_yaw, m_pitch) * m_distance;
}

void CameraControl::place() {
    const glm::vec3 d = direction(m_yaw, m_pitch);
    if (m_mode == Mode::Orbit)
        m_camera.position = m_camera.target - d * m_distance;
    else
        m_camera.target = m_camera.position + d * m_distance;
    m_camera.up = glm::vec3(0.0f, 1.0f, 0.0f);
}

bool CameraControl::update(const CameraInput& in) {
    const bool turned = in.rotate != glm::vec2(0.0f);
    const bool moved = in.pan != glm::vec2(0.0f) || in.zoom != 0.0f || in.move != glm::vec3(0.0f);
    if (!turned && !moved) return false;
    const float sign = m_mode == Mode::Orbit ? -1.0f : 1.0f; // orbit drags the scene, fly turns the head
    m_yaw += sign * in.rotate.x * kRadiansPerPixel;
    m_pitch = std::clamp(m_pitch - sign * in.rotate.y * kRadiansPerPixel, -kPitchLimit, kPitchLimit);
    const glm::vec3 forward = direction(m_yaw, m_pitch);
    const glm::vec3 right = glm::normalize(glm::cross(forward, glm::vec3(0.0f, 1.0f, 0.0f)));
    const glm::vec3 up = glm::cross(right, forward);
    if (m_mode == Mode::Orbit) {
        // Pan moves the target in the view plane, one pixel about one pixel's worth at the target.
        const float perPixel = 2.0f * m_distance * std::tan(0.5f * m_camera.yFov) / 720.0f;
        m_camera.target += (-in.pan.x * right + in.pan.y * up) * perPixel;
        m_distance = std::clamp(m_distance * std::pow(0.9f, in.zoom), 1e-3f * m_radius, 100.0f * m_radius);
    } else {
        const float speed = m_radius * (in.fast ? 1.5f : 0.4f) * in.seconds;
        m_camera.position += (in.move.x * right + in.move.y * up + in.move.z * forward) * speed;
        m_camera.position += forward * (in.zoom * 0.05f * m_radius);
    }
    place();
    return true;
}

} // namespace penumbra::viewer
