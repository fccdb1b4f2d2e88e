// Writes the generated part of the fuzz seed corpora: small valid glTF (.gltf with data-URI
// buffers and images, .glb with a BIN chunk) and EXR files (Penumbra's writeExr and OpenEXR's
// own writers, one layout or compression each), so that the fuzzers start from every branch
// of the loaders. Usage: penumbra-fuzz-seeds <corpus dir> (tests/fuzz/corpus; README.md).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfMultiPartOutputFile.h>
#include <ImfOutputFile.h>
#include <ImfOutputPart.h>
#include <ImfPartType.h>
#include <ImfTiledOutputFile.h>
#include <half.h>

#include "penumbra/image_io.h"

namespace fs = std::filesystem;

namespace {

void writeBytes(const fs::path& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
    std::printf("%6zu bytes  %s\n", bytes.size(), path.c_str());
}

std::string readBytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string base64(const std::string& in) {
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

// A binary buffer built from typed arrays, each in a 4-byte aligned buffer view.
struct Bin {
    std::string bytes;
    std::vector<std::string> views;
    template <typename T> int view(const std::vector<T>& data) {
        while (bytes.size() % 4)
            bytes.push_back('\0');
        views.push_back("{\"buffer\":0,\"byteOffset\":" + std::to_string(bytes.size()) +
                        ",\"byteLength\":" + std::to_string(data.size() * sizeof(T)) + "}");
        bytes.append(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(T));
        return int(views.size() - 1);
    }
    int raw(const std::string& data) {
        while (bytes.size() % 4)
            bytes.push_back('\0');
        views.push_back("{\"buffer\":0,\"byteOffset\":" + std::to_string(bytes.size()) +
                        ",\"byteLength\":" + std::to_string(data.size()) + "}");
        bytes += data;
        return int(views.size() - 1);
    }
    std::string viewsJson() const {
        std::string s;
        for (size_t i = 0; i < views.size(); ++i)
            s += (i ? "," : "") + views[i];
        return s;
    }
    // The "buffers" array: a data URI, or (uri empty) a GLB's BIN chunk.
    std::string buffersJson(bool dataUri) const {
        return "[{\"byteLength\":" + std::to_string(bytes.size()) +
               (dataUri ? ",\"uri\":\"data:application/octet-stream;base64," + base64(bytes) + "\"" : "") + "}]";
    }
};

std::string glb(std::string json, std::string bin) {
    while (json.size() % 4)
        json.push_back(' ');
    while (bin.size() % 4)
        bin.push_back('\0');
    const auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    const uint32_t total = uint32_t(12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size()));
    std::string out = "glTF" + u32(2) + u32(total) + u32(uint32_t(json.size())) + u32(0x4E4F534Au) + json;
    if (!bin.empty()) out += u32(uint32_t(bin.size())) + u32(0x004E4942u) + bin;
    return out;
}

// A 2x2 RGBA PNG, through Penumbra's own writer.
std::string tinyPng(const fs::path& scratch) {
    penumbra::Image8 img(2, 2);
    const uint8_t texels[16] = {188, 188, 188, 255, 255, 0, 0, 255, 0, 128, 0, 128, 0, 0, 64, 255};
    std::memcpy(img.pixels.data(), texels, sizeof(texels));
    const fs::path p = scratch / "tiny.png";
    if (!penumbra::writePng(p, img)) return {};
    std::string bytes = readBytes(p);
    fs::remove(p);
    return bytes;
}

const char* kAsset = "\"asset\":{\"version\":\"2.0\",\"generator\":\"penumbra-fuzz-seeds\"}";

void gltfSeeds(const fs::path& dir, const fs::path& scratch) {
    const std::string png = tinyPng(scratch);
    { // The smallest scene: one triangle, positions only, in a data URI.
        Bin b;
        b.view(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0});
        writeBytes(dir / "triangle.gltf",
                   std::string("{") + kAsset + ",\"buffers\":" + b.buffersJson(true) + ",\"bufferViews\":[" +
                       b.viewsJson() +
                       "],\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\","
                       "\"min\":[0,0,0],\"max\":[1,1,0]}],\"meshes\":[{\"primitives\":[{\"attributes\":{"
                       "\"POSITION\":0}}]}],\"scenes\":[{\"nodes\":[0]}],\"scene\":0,\"nodes\":[{\"mesh\":0}]}");
    }
    { // A textured quad: indices, normals, UVs, a normal map (MikkTSpace tangents), every
      // material texture, the supported extensions, lights, a camera and a node hierarchy.
        Bin b;
        b.view(std::vector<float>{-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0});
        b.view(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1});
        b.view(std::vector<float>{0, 1, 1, 1, 1, 0, 0, 0});
        b.view(std::vector<uint16_t>{0, 1, 2, 0, 2, 3});
        const std::string tex = "{\"index\":0,\"extensions\":{\"KHR_texture_transform\":{\"offset\":[0.5,0],"
                                "\"rotation\":0.1,\"scale\":[2,2]}}}";
        writeBytes(
            dir / "textured_quad.gltf",
            std::string("{") + kAsset +
                ",\"extensionsUsed\":[\"KHR_lights_punctual\",\"KHR_materials_emissive_strength\","
                "\"KHR_materials_specular\",\"KHR_texture_transform\"],\"buffers\":" +
                b.buffersJson(true) + ",\"bufferViews\":[" + b.viewsJson() +
                "],\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\"},"
                "{\"bufferView\":1,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\"},"
                "{\"bufferView\":2,\"componentType\":5126,\"count\":4,\"type\":\"VEC2\"},"
                "{\"bufferView\":3,\"componentType\":5123,\"count\":6,\"type\":\"SCALAR\"}],"
                "\"images\":[{\"uri\":\"data:image/png;base64," +
                base64(png) +
                "\"}],\"samplers\":[{\"magFilter\":9728,\"minFilter\":9987,\"wrapS\":33071,\"wrapT\":33648}],"
                "\"textures\":[{\"source\":0,\"sampler\":0}],\"materials\":[{\"name\":\"m\",\"pbrMetallicRoughness\":{"
                "\"baseColorFactor\":[1,0.5,0.25,1],\"baseColorTexture\":" +
                tex +
                ",\"metallicFactor\":0.5,\"roughnessFactor\":0.3,\"metallicRoughnessTexture\":{\"index\":0}},"
                "\"normalTexture\":{\"index\":0,\"scale\":0.8},\"occlusionTexture\":{\"index\":0},"
                "\"emissiveTexture\":{\"index\":0},\"emissiveFactor\":[1,1,1],\"alphaMode\":\"MASK\","
                "\"alphaCutoff\":0.4,\"doubleSided\":true,\"extensions\":{\"KHR_materials_emissive_strength\":{"
                "\"emissiveStrength\":2},\"KHR_materials_specular\":{\"specularFactor\":0.5,"
                "\"specularColorFactor\":[1,0.9,0.8]}}}],"
                "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"NORMAL\":1,\"TEXCOORD_0\":2},"
                "\"indices\":3,\"material\":0}]}],"
                "\"cameras\":[{\"type\":\"perspective\",\"perspective\":{\"yfov\":0.9,\"znear\":0.01,"
                "\"zfar\":100,\"aspectRatio\":1.5}}],"
                "\"extensions\":{\"KHR_lights_punctual\":{\"lights\":[{\"type\":\"point\",\"color\":[1,1,1],"
                "\"intensity\":10,\"range\":20},{\"type\":\"spot\",\"intensity\":5,\"spot\":{"
                "\"innerConeAngle\":0.2,\"outerConeAngle\":0.6}},{\"type\":\"directional\",\"intensity\":3}]}},"
                "\"scenes\":[{\"nodes\":[0]}],\"scene\":0,\"nodes\":[{\"children\":[1,2,3,4],"
                "\"rotation\":[0,0.3826834,0,0.9238795],\"scale\":[2,2,2],\"translation\":[0,1,0]},"
                "{\"mesh\":0},{\"camera\":0,\"translation\":[0,0,3]},"
                "{\"extensions\":{\"KHR_lights_punctual\":{\"light\":0}},\"translation\":[0,2,1]},"
                "{\"extensions\":{\"KHR_lights_punctual\":{\"light\":1}},\"children\":[5]},"
                "{\"extensions\":{\"KHR_lights_punctual\":{\"light\":2}}}]}");
    }
    { // GLB: a BIN chunk, 8-bit indices, a triangle strip, a node matrix, an orthographic
      // camera (skipped with a warning) and an image stored in a buffer view.
        Bin b;
        b.view(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0});
        b.view(std::vector<uint8_t>{0, 1, 2, 3});
        b.view(std::vector<uint16_t>{0, 0, 65535, 0, 0, 65535, 65535, 65535});
        b.view(std::vector<uint8_t>{255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255});
        b.raw(png);
        const std::string json =
            std::string("{") + kAsset + ",\"buffers\":" + b.buffersJson(false) + ",\"bufferViews\":[" + b.viewsJson() +
            "],\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\"},"
            "{\"bufferView\":1,\"componentType\":5121,\"count\":4,\"type\":\"SCALAR\"},"
            "{\"bufferView\":2,\"componentType\":5123,\"normalized\":true,\"count\":4,\"type\":\"VEC2\"},"
            "{\"bufferView\":3,\"componentType\":5121,\"normalized\":true,\"count\":4,\"type\":\"VEC4\"}],"
            "\"images\":[{\"bufferView\":4,\"mimeType\":\"image/png\"}],\"textures\":[{\"source\":0}],"
            "\"materials\":[{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0}},\"alphaMode\":\"BLEND\"}],"
            "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"TEXCOORD_0\":2,\"COLOR_0\":3},"
            "\"indices\":1,\"mode\":5,\"material\":0}]}],"
            "\"cameras\":[{\"type\":\"orthographic\",\"orthographic\":{\"xmag\":1,\"ymag\":1,\"znear\":0.1,"
            "\"zfar\":10}},{\"type\":\"perspective\",\"perspective\":{\"yfov\":0.7,\"znear\":0.1}}],"
            "\"scenes\":[{\"nodes\":[0,1,2]}],\"nodes\":[{\"mesh\":0,\"matrix\":[1,0,0,0,0,1,0,0,0,0,1,0,0.5,0,0,1]},"
            "{\"camera\":0},{\"camera\":1,\"translation\":[0.5,0.5,4]}]}";
        writeBytes(dir / "strip_image_view.glb", glb(json, b.bytes));
    }
    { // GLB: a sparse accessor over a triangle fan, tangents given, two UV sets.
        Bin b;
        b.view(std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
        b.view(std::vector<uint32_t>{1, 3});
        b.view(std::vector<float>{2, 0, 0, 0, 2, 0});
        b.view(std::vector<float>{1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, -1, 1, 0, 0, 1});
        b.view(std::vector<uint8_t>{0, 0, 255, 0, 255, 255, 0, 255});
        const std::string json =
            std::string("{") + kAsset + ",\"buffers\":" + b.buffersJson(false) + ",\"bufferViews\":[" + b.viewsJson() +
            "],\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\","
            "\"sparse\":{\"count\":2,\"indices\":{\"bufferView\":1,\"componentType\":5125},\"values\":{"
            "\"bufferView\":2}}},"
            "{\"bufferView\":3,\"componentType\":5126,\"count\":4,\"type\":\"VEC4\"},"
            "{\"bufferView\":4,\"componentType\":5121,\"normalized\":true,\"count\":4,\"type\":\"VEC2\"}],"
            "\"materials\":[{\"normalTexture\":{\"index\":0,\"texCoord\":1}}],"
            "\"textures\":[{}],"
            "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"TANGENT\":1,\"TEXCOORD_0\":2,"
            "\"TEXCOORD_1\":2},\"mode\":6,\"material\":0}]}],"
            "\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0,\"scale\":[1,-1,1]}]}";
        writeBytes(dir / "sparse_fan.glb", glb(json, b.bytes));
    }
}

// An RGBA float image with a gradient, `w` x `h`.
penumbra::ImageF gradient(uint32_t w, uint32_t h) {
    penumbra::ImageF img(w, h);
    for (size_t i = 0; i < img.pixels.size(); ++i)
        img.pixels[i] = 0.25f * float(i % 7) + 0.01f * float(i);
    return img;
}

// One scanline file through OpenEXR with the given channels, type and compression.
void scanline(const fs::path& path, const std::vector<const char*>& names, Imf::PixelType type, Imf::Compression c,
              int w, int h, Imath::Box2i dataWindow = {}, bool nonFinite = false) {
    Imf::Header header(w, h);
    if (!dataWindow.isEmpty()) header.dataWindow() = dataWindow;
    header.compression() = c;
    const Imath::Box2i dw = header.dataWindow();
    const int dw_w = dw.max.x - dw.min.x + 1, dw_h = dw.max.y - dw.min.y + 1;
    const size_t n = size_t(dw_w) * size_t(dw_h);
    std::vector<std::vector<float>> floats(names.size(), std::vector<float>(n));
    std::vector<std::vector<half>> halves(names.size(), std::vector<half>(n));
    std::vector<std::vector<uint32_t>> uints(names.size(), std::vector<uint32_t>(n));
    Imf::FrameBuffer fb;
    for (size_t c2 = 0; c2 < names.size(); ++c2) {
        header.channels().insert(names[c2], Imf::Channel(type));
        for (size_t i = 0; i < n; ++i) {
            floats[c2][i] = 0.1f * float(i + c2);
            halves[c2][i] = half(floats[c2][i]);
            uints[c2][i] = uint32_t(i * 3 + c2);
        }
        if (nonFinite && c2 == 0) {
            floats[c2][0] = std::numeric_limits<float>::quiet_NaN();
            floats[c2][n - 1] = std::numeric_limits<float>::infinity();
        }
        char* base = type == Imf::HALF    ? reinterpret_cast<char*>(halves[c2].data())
                     : type == Imf::FLOAT ? reinterpret_cast<char*>(floats[c2].data())
                                          : reinterpret_cast<char*>(uints[c2].data());
        const size_t bytes = type == Imf::HALF ? 2 : 4;
        // Slices address pixel (x, y) as base + x * xStride + y * yStride; integer arithmetic
        // keeps a data window away from 0 from forming an out-of-range pointer.
        const intptr_t origin = reinterpret_cast<intptr_t>(base) - intptr_t(dw.min.x) * intptr_t(bytes) -
                                intptr_t(dw.min.y) * intptr_t(bytes) * intptr_t(dw_w);
        fb.insert(names[c2], Imf::Slice(type, reinterpret_cast<char*>(origin), bytes, bytes * size_t(dw_w)));
    }
    Imf::OutputFile file(path.c_str(), header);
    file.setFrameBuffer(fb);
    file.writePixels(dw_h);
}

// A tiled RGBA half file, one level or mip-mapped or rip-mapped.
void tiled(const fs::path& path, Imf::LevelMode mode, int w, int h) {
    Imf::Header header(w, h);
    header.setTileDescription(Imf::TileDescription(4, 4, mode, Imf::ROUND_DOWN));
    header.compression() = Imf::ZIP_COMPRESSION;
    const char* names[] = {"R", "G", "B", "A"};
    for (const char* n : names)
        header.channels().insert(n, Imf::Channel(Imf::HALF));
    Imf::TiledOutputFile file(path.c_str(), header);
    for (int ly = 0; ly < file.numYLevels(); ++ly)
        for (int lx = 0; lx < file.numXLevels(); ++lx) {
            if (mode != Imf::RIPMAP_LEVELS && lx != ly) continue;
            const int lw = file.levelWidth(lx), lh = file.levelHeight(ly);
            std::vector<half> px(size_t(lw) * size_t(lh) * 4, half(0.5f + 0.1f * float(lx + ly)));
            Imf::FrameBuffer fb;
            for (size_t c = 0; c < 4; ++c)
                fb.insert(names[c], Imf::Slice(Imf::HALF, reinterpret_cast<char*>(px.data() + c), 8, 8 * size_t(lw)));
            file.setFrameBuffer(fb);
            file.writeTiles(0, file.numXTiles(lx) - 1, 0, file.numYTiles(ly) - 1, lx, ly);
        }
}

// Two parts: the reader takes the first.
void multipart(const fs::path& path) {
    std::vector<Imf::Header> headers(2, Imf::Header(3, 2));
    for (size_t p = 0; p < 2; ++p) {
        headers[p].setName("part" + std::to_string(p));
        headers[p].setType(Imf::SCANLINEIMAGE);
        headers[p].channels().insert("Y", Imf::Channel(Imf::FLOAT));
    }
    Imf::MultiPartOutputFile file(path.c_str(), headers.data(), 2);
    for (int p = 0; p < 2; ++p) {
        std::vector<float> y(6, 0.3f * float(p + 1));
        Imf::OutputPart part(file, p);
        Imf::FrameBuffer fb;
        fb.insert("Y", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(y.data()), 4, 12));
        part.setFrameBuffer(fb);
        part.writePixels(2);
    }
}

void exrSeeds(const fs::path& dir) {
    const auto done = [&](const char* name) { writeBytes(dir / name, readBytes(dir / name)); };
    // Penumbra's own writer: RGBA, ZIP, float and half.
    if (!penumbra::writeExr(dir / "rgba_float_zip.exr", gradient(8, 4), penumbra::ExrPixelType::Float) ||
        !penumbra::writeExr(dir / "rgba_half_zip.exr", gradient(5, 3), penumbra::ExrPixelType::Half))
        throw std::runtime_error("writeExr failed");
    done("rgba_float_zip.exr");
    done("rgba_half_zip.exr");
    const std::vector<const char*> rgb = {"R", "G", "B"};
    scanline(dir / "rgb_half_none.exr", rgb, Imf::HALF, Imf::NO_COMPRESSION, 4, 2);
    done("rgb_half_none.exr");
    scanline(dir / "rgb_half_rle.exr", rgb, Imf::HALF, Imf::RLE_COMPRESSION, 6, 3);
    done("rgb_half_rle.exr");
    scanline(dir / "rgb_half_piz.exr", rgb, Imf::HALF, Imf::PIZ_COMPRESSION, 6, 3);
    done("rgb_half_piz.exr");
    scanline(dir / "rgb_float_pxr24.exr", rgb, Imf::FLOAT, Imf::PXR24_COMPRESSION, 5, 4);
    done("rgb_float_pxr24.exr");
    scanline(dir / "rgb_half_b44.exr", rgb, Imf::HALF, Imf::B44_COMPRESSION, 4, 4);
    done("rgb_half_b44.exr");
    scanline(dir / "rgb_half_dwaa.exr", rgb, Imf::HALF, Imf::DWAA_COMPRESSION, 8, 8);
    done("rgb_half_dwaa.exr");
    scanline(dir / "rgb_uint_zips.exr", rgb, Imf::UINT, Imf::ZIPS_COMPRESSION, 3, 3);
    done("rgb_uint_zips.exr");
    scanline(dir / "y_float_window.exr", {"Y"}, Imf::FLOAT, Imf::NO_COMPRESSION, 4, 4, Imath::Box2i({-2, 3}, {1, 5}));
    done("y_float_window.exr");
    scanline(dir / "rgba_float_nonfinite.exr", {"R", "G", "B", "A"}, Imf::FLOAT, Imf::NO_COMPRESSION, 3, 2, {}, true);
    done("rgba_float_nonfinite.exr");
    tiled(dir / "tiled_one_level.exr", Imf::ONE_LEVEL, 6, 5);
    done("tiled_one_level.exr");
    tiled(dir / "tiled_mipmap.exr", Imf::MIPMAP_LEVELS, 8, 8);
    done("tiled_mipmap.exr");
    tiled(dir / "tiled_ripmap.exr", Imf::RIPMAP_LEVELS, 4, 8);
    done("tiled_ripmap.exr");
    multipart(dir / "multipart_y.exr");
    done("multipart_y.exr");
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s <corpus dir>  (writes <dir>/gltf/* and <dir>/exr/*)\n", argv[0]);
        return 2;
    }
    try {
        const fs::path root = argv[1];
        fs::create_directories(root / "gltf");
        fs::create_directories(root / "exr");
        gltfSeeds(root / "gltf", root);
        exrSeeds(root / "exr");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "penumbra-fuzz-seeds: %s\n", e.what());
        return 1;
    }
    return 0;
}
