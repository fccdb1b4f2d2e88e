// Helpers for the glTF loader tests: a tiny document builder that packs typed arrays into
// one buffer (as a base64 data URI, an external .bin or a GLB BIN chunk) and writes files
// into a scratch folder under PENUMBRA_TEST_OUTPUT_DIR.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "penumbra/gltf.h"
#include "test_util.h"

namespace gltftest {

namespace fs = std::filesystem;

inline fs::path scratch(const std::string& name) {
    return penumbra::test::scratchPath("gltf", name);
}

inline fs::path writeFile(const std::string& name, const std::string& bytes) {
    const fs::path p = scratch(name);
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
    return p;
}

inline std::string readFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

inline std::string base64(const std::string& in) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < in.size(); i += 3) {
        uint32_t v = uint32_t(uint8_t(in[i])) << 16;
        if (i + 1 < in.size()) v |= uint32_t(uint8_t(in[i + 1])) << 8;
        if (i + 2 < in.size()) v |= uint32_t(uint8_t(in[i + 2]));
        out += k[(v >> 18) & 63];
        out += k[(v >> 12) & 63];
        out += i + 1 < in.size() ? k[(v >> 6) & 63] : '=';
        out += i + 2 < in.size() ? k[v & 63] : '=';
    }
    return out;
}

enum : int { kU8 = 5121, kU16 = 5123, kU32 = 5125, kF32 = 5126 };

// Accumulates buffer views and accessors; json() wraps them with the caller's other members.
struct Doc {
    std::string bin;
    std::vector<std::string> views, accessors;

    template <typename T> int view(const std::vector<T>& data, int stride = 0) {
        while (bin.size() % 4)
            bin.push_back('\0');
        const size_t offset = bin.size();
        bin.append(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(T));
        views.push_back("{\"buffer\":0,\"byteOffset\":" + std::to_string(offset) +
                        ",\"byteLength\":" + std::to_string(data.size() * sizeof(T)) +
                        (stride ? ",\"byteStride\":" + std::to_string(stride) : std::string()) + "}");
        return int(views.size() - 1);
    }
    int accessor(int view, int componentType, uint64_t count, const char* type, const std::string& extra = "") {
        accessors.push_back("{\"bufferView\":" + std::to_string(view) +
                            ",\"componentType\":" + std::to_string(componentType) +
                            ",\"count\":" + std::to_string(count) + ",\"type\":\"" + type + "\"" + extra + "}");
        return int(accessors.size() - 1);
    }
    template <typename T>
    int add(const std::vector<T>& data, int componentType, const char* type, int components,
            const std::string& extra = "") {
        const int v = view(data);
        return accessor(v, componentType, data.size() / size_t(components), type, extra);
    }
    static std::string join(const std::vector<std::string>& v) {
        std::string s;
        for (size_t i = 0; i < v.size(); ++i)
            s += (i ? "," : "") + v[i];
        return s;
    }
    // bufferUri: "" for a GLB's BIN chunk, else a URI; default a data URI of `bin`.
    std::string json(const std::string& rest, const char* bufferUri = nullptr) const {
        std::string uri = bufferUri ? bufferUri : "data:application/octet-stream;base64," + base64(bin);
        std::string buffer = "{\"byteLength\":" + std::to_string(bin.size()) +
                             (uri.empty() ? std::string() : ",\"uri\":\"" + uri + "\"") + "}";
        return "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[" + buffer + "],\"bufferViews\":[" + join(views) +
               "],\"accessors\":[" + join(accessors) + "]" + (rest.empty() ? "" : "," + rest) + "}";
    }
};

// One node with mesh 0 in scene 0.
inline const char* kOneNode = "\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}]";

inline std::vector<float> triangle() {
    return {0, 0, 0, 1, 0, 0, 0, 1, 0};
}

// A triangle document: POSITION accessor 0, one mesh, one node.
inline std::string triangleDoc(const std::string& primitiveExtra = "", const std::string& rest = "") {
    Doc d;
    d.add(triangle(), kF32, "VEC3", 3);
    return d.json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}" + primitiveExtra + "}]}]," +
                  kOneNode + rest);
}

inline std::string glb(const std::string& json, const std::string& bin) {
    std::string j = json, b = bin;
    while (j.size() % 4)
        j.push_back(' ');
    while (b.size() % 4)
        b.push_back('\0');
    const auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    const uint32_t total = uint32_t(12 + 8 + j.size() + (b.empty() ? 0 : 8 + b.size()));
    std::string out = "glTF" + u32(2) + u32(total) + u32(uint32_t(j.size())) + u32(0x4E4F534Au) + j;
    if (!b.empty()) out += u32(uint32_t(b.size())) + u32(0x004E4942u) + b;
    return out;
}

inline penumbra::Result<penumbra::Scene> load(const std::string& name, const std::string& content) {
    return penumbra::loadGltf(writeFile(name, content));
}

} // namespace gltftest
