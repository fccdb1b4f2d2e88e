// Shared pieces of the glTF loader: the context every stage reads (the parsed model and
// the name used in error lines) and the stages themselves, one file each.
// Not public: tinygltf types stay inside engine/src/scene.
#pragma once

#include <memory>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "penumbra/gltf.h"
#include "penumbra/scene.h"
#include "scene/tangents.h" // generateNormals, generateTangents

namespace penumbra::gltf {

struct Context {
    std::string file; // as given by the caller: the start of every error line
    const tinygltf::Model& model;
    const GltfLimits& limits;
    Error fail(const std::string& problem) const { return badInput(file + ": " + problem); }
    void warn(const std::string& problem) const;
};

// A validated view of one accessor: every element lies inside its buffer. A sparse
// accessor is resolved once into a dense copy that the view owns.
struct AccessorView {
    const uint8_t* data = nullptr;                     // null: no bufferView, every element is zero (glTF 3.6.2.3)
    std::shared_ptr<const std::vector<uint8_t>> owned; // a sparse accessor's dense elements
    size_t count = 0;
    size_t stride = 0;
    int componentType = 0;
    int components = 0;
    bool normalized = false;
};

// What an attribute (or the indices) may be (glTF 3.7.2.1 table).
struct AccessorRule {
    const char* what;          // "POSITION", "indices", ...
    std::vector<int> types;    // TINYGLTF_TYPE_*
    std::vector<int> floatOk;  // allowed component types read as they are
    std::vector<int> normOnly; // allowed component types only when normalized
};

// A buffer view whose range lies inside its buffer.
Result<const tinygltf::BufferView*> checkedBufferView(const Context& ctx, int index);
Result<AccessorView> viewAccessor(const Context& ctx, int index, const AccessorRule& rule);
// Element i as floats (normalized integers mapped per glTF 3.11); missing components 0.
glm::vec4 readFloat4(const AccessorView& v, size_t i);
uint32_t readIndex(const AccessorView& v, size_t i);

// " over the limit NAME = VALUE (--limit NAME=N raises it)": the end of every limit's error.
std::string overLimit(const char* name, uint64_t value);

// Files: the main file and every external URI go through these, so that reads are bounded
// and URIs stay inside the file's folder (gltf_files.cpp).
struct FileAccess {
    GltfLimits limits;
    std::string file;                                // the glTF file, for error lines
    std::filesystem::path baseDir;                   // absolute, lexically normal
    std::string firstError;                          // the first refused or failed URI
    std::vector<std::vector<uint8_t>> encodedImages; // per image index: bytes from a URI
};
Result<std::vector<uint8_t>> readFileLimited(const std::filesystem::path& path, const std::string& name,
                                             uint64_t maxBytes);
// Callbacks for tinygltf, reading through `access` (kept alive by the caller).
tinygltf::FsCallbacks fsCallbacks(FileAccess& access);
bool captureImage(tinygltf::Image* image, int index, std::string* err, std::string* warn, int, int,
                  const unsigned char* bytes, int size, void* access);

// Decoded images: one per model.images entry, from the bytes the loader kept for URIs
// (`encoded`, empty where the image lives in a buffer view).
Result<std::vector<Image>> decodeImages(const Context& ctx, const std::vector<std::vector<uint8_t>>& encoded);
Result<Image> decodeImage(const std::string& where, const uint8_t* bytes, size_t size, const GltfLimits& limits);

Result<void> loadSamplers(const Context& ctx, Scene& scene);
Result<void> loadMaterials(const Context& ctx, Scene& scene);

// Meshes: firstMesh[m] is the index in Scene::meshes of glTF mesh m's first primitive.
Result<void> loadMeshes(const Context& ctx, Scene& scene, std::vector<uint32_t>& firstMesh);
// Nodes of the default scene: instances, cameras, lights.
Result<void> loadNodes(const Context& ctx, Scene& scene, const std::vector<uint32_t>& firstMesh);

} // namespace penumbra::gltf
