// MikkTSpace tangents (Mikkelsen, "Simulation of Wrinkled Surfaces Revisited", 2008) for
// triangle lists: the results of mikktspace.c's genTangSpaceDefault (as in Blender; angular
// threshold 180 degrees), computed in linear time. Not public: the glTF loader's
// generateTangents (tangents.h) turns these per-corner results into vertices.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace penumbra::mikktspace {

// One tangent per corner: result[3 f + k] belongs to corner k of triangle f. uvs follow
// MikkTSpace's convention (v up, the bitangent follows +v). xyz is unit length and
// perpendicular to the corner's normal, except where mikktspace.c itself gives otherwise:
// (1, 0, 0) at a corner no triangle gives a direction to, zero where directions cancel,
// NaN from non-finite input. w = +1 where the UV mapping keeps orientation, -1 where it
// mirrors. Every index must be below positions.size(); normals and uvs are as long.
std::vector<glm::vec4> cornerTangents(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                                      std::span<const glm::vec2> uvs, std::span<const uint32_t> indices);

} // namespace penumbra::mikktspace
