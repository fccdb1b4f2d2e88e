// glTF 2.0 loading (.gltf with external or data-URI resources, and .glb) into a Scene.
// Hostile files are expected: every index, size and offset is checked before it is used,
// external URIs may not leave the file's folder, and every failure is one line naming the
// file and the problem. Unsupported optional extensions give one warning line on stderr.
#pragma once

#include <filesystem>

#include "penumbra/error.h"
#include "penumbra/scene.h"

namespace penumbra {

// Cameras keep the file's order of traversal: the default scene's root nodes in order,
// each depth first (a node before its children), so `--camera N` is the N-th camera met.
// The result has passed validateScene.
Result<Scene> loadGltf(const std::filesystem::path& path);

} // namespace penumbra
