// glTF 2.0 loading (.gltf with external or data-URI resources, and .glb) into a Scene.
// Hostile files are expected: every index, size and offset is checked before it is used,
// external URIs may not leave the file's folder, and every failure is one line naming the
// file and the problem. Unsupported optional extensions give one warning line on stderr.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "penumbra/error.h"
#include "penumbra/image_io.h"
#include "penumbra/scene.h"

namespace penumbra {

// What a glTF file may make Penumbra read and allocate, each checked before the read or the
// allocation. An error names the limit it hit ("... over the limit file-bytes = 1073741824")
// and the CLI's `--limit NAME=VALUE` raises it.
struct GltfLimits {
    uint64_t fileBytes = uint64_t(1) << 30;    // file-bytes: the .gltf/.glb and every external file
    uint64_t dataUriBytes = uint64_t(1) << 28; // data-uri-bytes: one data: URI, as written (base64)
    uint32_t imageSide = kMaxImageDimension;   // image-side: either side of a decoded image
    uint64_t imagePixels = kMaxImagePixels;    // image-pixels: width x height of a decoded image
    uint64_t triangles = uint64_t(1) << 26;    // triangles: over every instance of every mesh
    uint32_t nodeDepth = 256;                  // node-depth: of the node hierarchy (at most kMaxNodeDepth)
    uint64_t zeroElements = uint64_t(1) << 24; // zero-elements: of an accessor without a buffer view
    // External URIs may resolve outside the file's folder (absolute paths and '..' allowed;
    // schemes other than data: are refused all the same). Off by default.
    bool urisOutsideFolder = false;

    static constexpr uint32_t kMaxNodeDepth = 4096; // the loader walks nodes recursively
    // Sets the limit called `name` (as above); an error for an unknown name or a bad value.
    Result<void> set(std::string_view name, uint64_t value);
    static std::vector<std::string_view> names();
};

// Cameras keep the file's order of traversal: the default scene's root nodes in order,
// each depth first (a node before its children), so `--camera N` is the N-th camera met.
// The result has passed validateScene.
Result<Scene> loadGltf(const std::filesystem::path& path, const GltfLimits& limits = {});

} // namespace penumbra
