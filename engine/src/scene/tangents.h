// Generated shading frames for glTF meshes that lack them (tangents.cpp): area-weighted
// normals, and MikkTSpace tangents as glTF 2.0 asks for, with the vertex splits they need.
// Not public; the tests call them directly.
#pragma once

#include <cstdint>

#include "penumbra/scene.h"

namespace penumbra::gltf {

// Unnormalised area-weighted vertex normals (the caller makes them unit length).
void generateNormals(Mesh& mesh);

// MikkTSpace tangents from UV set texCoord (0 or 1, which must be present) and the mesh's
// unit normals. MikkTSpace gives one tangent per triangle corner; a vertex whose corners
// get different tangents (a UV mirror seam, say) becomes one vertex per tangent, every
// attribute copied and the indices remapped. Vertices keep their indices; the copies are
// appended. Every tangent is finite, unit length and perpendicular to its normal.
void generateTangents(Mesh& mesh, uint32_t texCoord);

} // namespace penumbra::gltf
