// glTF loader on well-formed files: hierarchy transforms, index types, generated normals
// and tangents, strips and fans, materials and texture slots, texture transforms, lights,
// cameras, extensions, and the three containers (data URI, external files, GLB).
#include <cmath>
#include <string>

#include <unistd.h>

#include "gltf_test_util.h"
#include "penumbra/image_io.h"

using namespace gltftest;
using penumbra::Scene;

namespace {

constexpr float kHalfSqrt2 = 0.70710678f;

void expectVec(const glm::vec3& a, const glm::vec3& b, float eps = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}

glm::vec3 world(const Scene& s, size_t instance, size_t vertex) {
    const auto& inst = s.instances[instance];
    return glm::vec3(inst.worldFromLocal * glm::vec4(s.meshes[inst.mesh].positions[vertex], 1.0f));
}

// A 1x1 PNG with one RGBA texel. The file is named by its texel and this process: ctest runs
// the tests as parallel processes, and one shared name let a test read another's texel.
std::string png(uint8_t r, uint8_t g, uint8_t b, uint8_t a) {
    penumbra::Image8 img(1, 1);
    img.pixels = {r, g, b, a};
    const auto p = scratch("texel-" + std::to_string(r) + "-" + std::to_string(g) + "-" + std::to_string(b) + "-" +
                           std::to_string(a) + "-" + std::to_string(::getpid()) + ".png");
    EXPECT_TRUE(penumbra::writePng(p, img).ok());
    return readFile(p);
}

std::string pngUri(uint8_t r, uint8_t g, uint8_t b, uint8_t a) {
    return "data:image/png;base64," + base64(png(r, g, b, a));
}

// Material 0 with a normal map on TEXCOORD_0 (so the loader generates tangents).
std::string normalMapped() {
    return "\"materials\":[{\"normalTexture\":{\"index\":0}}],\"textures\":[{\"source\":0}],\"images\":[{\"uri\":\"" +
           pngUri(128, 128, 255, 255) + "\"}],";
}

} // namespace

TEST(Gltf, HierarchyComposesTrsAndMatrix) {
    Doc d;
    d.add(triangle(), kF32, "VEC3", 3);
    // Parent: T(1,0,0) R(90 deg about +Y) S(2); child: matrix translating by (0,0,1).
    const std::string nodes = "\"nodes\":[{\"translation\":[1,0,0],\"rotation\":[0," + std::to_string(kHalfSqrt2) +
                              ",0," + std::to_string(kHalfSqrt2) + "],\"scale\":[2,2,2],\"children\":[1]}," +
                              "{\"matrix\":[1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,1,1],\"mesh\":0}]";
    auto s = load("hierarchy.gltf", d.json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}]," +
                                           nodes + ",\"scenes\":[{\"nodes\":[0]}],\"scene\":0"));
    ASSERT_TRUE(s) << s.error().message;
    ASSERT_EQ(s->instances.size(), 1u);
    // (0,0,0) -> child (0,0,1) -> scale (0,0,2) -> rotate about Y (2,0,0) -> translate (3,0,0).
    expectVec(world(*s, 0, 0), {3, 0, 0});
    // (1,0,0) -> (1,0,1) -> (2,0,2) -> (2,0,-2) -> (3,0,-2).
    expectVec(world(*s, 0, 1), {3, 0, -2});
    expectVec(world(*s, 0, 2), {3, 2, 0});
}

TEST(Gltf, EveryIndexTypeAndNonIndexed) {
    const std::vector<float> quad = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    const std::vector<uint32_t> expected = {0, 1, 2, 0, 2, 3};
    for (int type : {kU8, kU16, kU32}) {
        Doc d;
        d.add(quad, kF32, "VEC3", 3);
        if (type == kU8) d.add(std::vector<uint8_t>{0, 1, 2, 0, 2, 3}, kU8, "SCALAR", 1);
        if (type == kU16) d.add(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, kU16, "SCALAR", 1);
        if (type == kU32) d.add(std::vector<uint32_t>{0, 1, 2, 0, 2, 3}, kU32, "SCALAR", 1);
        auto s = load("indices" + std::to_string(type) + ".gltf",
                      d.json(std::string("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},"
                                         "\"indices\":1}]}],") +
                             kOneNode));
        ASSERT_TRUE(s) << s.error().message;
        EXPECT_EQ(s->meshes[0].indices, expected) << "component type " << type;
    }
    Doc d;
    d.add(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, kF32, "VEC3", 3);
    auto s = load("non_indexed.gltf",
                  d.json(std::string("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}],") + kOneNode));
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_EQ(s->meshes[0].indices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
}

TEST(Gltf, MissingNormalsAreAreaWeighted) {
    // Vertex 0 is shared by a triangle facing +Z (area 2) and one facing +Y (area 1).
    Doc d;
    d.add(std::vector<float>{0, 0, 0, 2, 0, 0, 0, 2, 0, 0, 0, 2, 1, 0, 0}, kF32, "VEC3", 3);
    d.add(std::vector<uint16_t>{0, 1, 2, 0, 3, 4}, kU16, "SCALAR", 1);
    auto s =
        load("normals.gltf",
             d.json(std::string("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1}]}],") +
                    kOneNode));
    ASSERT_TRUE(s) << s.error().message;
    const auto& n = s->meshes[0].normals;
    ASSERT_EQ(n.size(), 5u);
    expectVec(n[0], glm::normalize(glm::vec3(0, 1, 2)));
    expectVec(n[1], {0, 0, 1});
    expectVec(n[3], {0, 1, 0});
}

TEST(Gltf, GeneratedTangentsAreMinusOneWhereUvsAreMirrored) {
    // Two separate quads facing +Z; the second's U runs right to left (a mirrored texture).
    Doc d;
    d.add(std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0, 0, 3, 0, 0, 3, 1, 0, 2, 1, 0}, kF32, "VEC3", 3);
    // glTF UVs: origin top left, so the upright image has v = 1 at the bottom.
    d.add(std::vector<float>{0, 1, 1, 1, 1, 0, 0, 0, 1, 1, 0, 1, 0, 0, 1, 0}, kF32, "VEC2", 2);
    d.add(std::vector<uint8_t>{0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7}, kU8, "SCALAR", 1);
    auto s = load("tangents.gltf",
                  d.json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"TEXCOORD_0\":1},"
                         "\"indices\":2,\"material\":0}]}],\"materials\":[{\"normalTexture\":{\"index\":0}}],"
                         "\"textures\":[{\"source\":0}],\"images\":[{\"uri\":\"" +
                         pngUri(128, 128, 255, 255) + "\"}]," + kOneNode));
    ASSERT_TRUE(s) << s.error().message;
    const auto& t = s->meshes[0].tangents;
    ASSERT_EQ(t.size(), 8u);
    for (int v = 0; v < 4; ++v) {
        EXPECT_EQ(t[size_t(v)].w, 1.0f) << "vertex " << v;
        expectVec(glm::vec3(t[size_t(v)]), {1, 0, 0});
        EXPECT_EQ(t[size_t(v) + 4].w, -1.0f) << "vertex " << v + 4;
        expectVec(glm::vec3(t[size_t(v) + 4]), {-1, 0, 0});
    }
}

TEST(Gltf, SparseAccessorsReplaceElementsOfTheBaseOrOfZeros) {
    Doc d;
    const int base = d.view(triangle());
    const int indices = d.view(std::vector<uint16_t>{0, 2});
    const int values = d.view(std::vector<float>{5, 5, 5, 7, 7, 7});
    const int zeroIndex = d.view(std::vector<uint8_t>{1});
    const int zeroValue = d.view(std::vector<float>{3, 4, 5});
    // Accessor 0: the triangle with corners 0 and 2 replaced. Accessor 1: no buffer view, so
    // zeros with corner 1 replaced.
    d.accessor(base, kF32, 3, "VEC3",
               ",\"sparse\":{\"count\":2,\"indices\":{\"bufferView\":" + std::to_string(indices) +
                   ",\"componentType\":5123},\"values\":{\"bufferView\":" + std::to_string(values) + "}}");
    d.accessors.push_back("{\"componentType\":5126,\"count\":3,\"type\":\"VEC3\",\"sparse\":{\"count\":1,"
                          "\"indices\":{\"bufferView\":" +
                          std::to_string(zeroIndex) +
                          ",\"componentType\":5121},\"values\":{\"bufferView\":" + std::to_string(zeroValue) + "}}}");
    auto s = load("sparse.gltf", d.json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}},"
                                        "{\"attributes\":{\"POSITION\":1}}]}]," +
                                        std::string(kOneNode)));
    ASSERT_TRUE(s) << s.error().message;
    ASSERT_EQ(s->meshes.size(), 2u);
    const auto& a = s->meshes[0].positions;
    const auto& b = s->meshes[1].positions;
    ASSERT_EQ(a.size(), 3u);
    ASSERT_EQ(b.size(), 3u);
    expectVec(a[0], {5, 5, 5});
    expectVec(a[1], {1, 0, 0});
    expectVec(a[2], {7, 7, 7});
    expectVec(b[0], {0, 0, 0});
    expectVec(b[1], {3, 4, 5});
    expectVec(b[2], {0, 0, 0});
}

TEST(Gltf, GeneratedTangentsSplitMirrorSeamVertices) {
    // Two quads facing +Z sharing the column x = 1; the right one's U runs right to left, so
    // MikkTSpace gives the seam vertices 1 and 4 a tangent per side.
    Doc d;
    d.add(std::vector<float>{0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 1, 1, 0, 2, 1, 0}, kF32, "VEC3", 3);
    d.add(std::vector<float>{0, 1, 1, 1, 0, 1, 0, 0, 1, 0, 0, 0}, kF32, "VEC2", 2);
    d.add(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, kF32, "VEC3", 3);
    d.add(std::vector<float>{0.0f, 0.5f, 0.1f, 0.5f, 0.2f, 0.5f, 0.3f, 0.5f, 0.4f, 0.5f, 0.5f, 0.5f}, kF32, "VEC2", 2);
    d.add(std::vector<float>{0.1f, 0, 0, 1, 0.2f, 0, 0, 1, 0.3f, 0, 0, 1, 0.4f, 0, 0, 1, 0.5f, 0, 0, 1, 0.6f, 0, 0, 1},
          kF32, "VEC4", 4);
    d.add(std::vector<uint8_t>{0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4}, kU8, "SCALAR", 1);
    auto s = load("mirror_seam.gltf",
                  d.json(std::string("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"TEXCOORD_0\":1,"
                                     "\"NORMAL\":2,\"TEXCOORD_1\":3,\"COLOR_0\":4},\"indices\":5,\"material\":0}]}],") +
                         normalMapped() + kOneNode));
    ASSERT_TRUE(s) << s.error().message;
    const penumbra::Mesh& m = s->meshes[0];
    // The left quad (first in the index list) keeps vertices 1 and 4; the right one gets
    // copies 6 (of 1) and 7 (of 4), with every attribute.
    ASSERT_EQ(m.positions.size(), 8u);
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 4, 0, 4, 3, 6, 2, 5, 6, 5, 7}));
    for (const auto& [copy, from] : {std::pair<size_t, size_t>{6, 1}, {7, 4}}) {
        EXPECT_EQ(m.positions[copy], m.positions[from]) << copy;
        EXPECT_EQ(m.normals[copy], m.normals[from]) << copy;
        EXPECT_EQ(m.uv0[copy], m.uv0[from]) << copy;
        EXPECT_EQ(m.uv1[copy], m.uv1[from]) << copy;
        EXPECT_EQ(m.colors[copy], m.colors[from]) << copy;
    }
    ASSERT_EQ(m.tangents.size(), 8u);
    for (size_t c = 0; c < m.indices.size(); ++c) {
        const glm::vec4& t = m.tangents[m.indices[c]];
        const float side = c < 6 ? 1.0f : -1.0f; // +U runs +X on the left, -X on the right
        EXPECT_EQ(t.w, side) << "corner " << c;
        expectVec(glm::vec3(t), {side, 0, 0});
    }
}

TEST(Gltf, GeneratedTangentsSplitNothingOnASmoothMapping) {
    // A bent 2 x 2 grid with generated normals and an ordinary (unmirrored) mapping.
    Doc d;
    std::vector<float> pos, uv;
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
            pos.insert(pos.end(), {float(i), float(j), 0.2f * float(i * i)});
            uv.insert(uv.end(), {float(i) / 2, 1.0f - float(j) / 2});
        }
    const std::vector<uint8_t> idx{0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4, 3, 4, 7, 3, 7, 6, 4, 5, 8, 4, 8, 7};
    d.add(pos, kF32, "VEC3", 3);
    d.add(uv, kF32, "VEC2", 2);
    d.add(idx, kU8, "SCALAR", 1);
    auto s = load("smooth_tangents.gltf",
                  d.json(std::string("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"TEXCOORD_0\":1},"
                                     "\"indices\":2,\"material\":0}]}],") +
                         normalMapped() + kOneNode));
    ASSERT_TRUE(s) << s.error().message;
    const penumbra::Mesh& m = s->meshes[0];
    EXPECT_EQ(m.positions.size(), 9u);
    EXPECT_EQ(m.indices, std::vector<uint32_t>(idx.begin(), idx.end()));
    ASSERT_EQ(m.tangents.size(), 9u);
    for (size_t v = 0; v < 9; ++v) {
        EXPECT_EQ(m.tangents[v].w, 1.0f) << "vertex " << v;
        EXPECT_NEAR(glm::dot(glm::vec3(m.tangents[v]), m.normals[v]), 0.0f, 1e-6f) << "vertex " << v;
        EXPECT_GT(m.tangents[v].x, 0.8f) << "vertex " << v; // +U is +X, bent towards +Z (slope up to 0.8)
    }
}

TEST(Gltf, StripAndFanBecomeTriangleLists) {
    Doc d;
    d.add(std::vector<float>{0, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 2, 0, 0}, kF32, "VEC3", 3);
    d.add(std::vector<uint16_t>{0, 1, 2, 3, 4}, kU16, "SCALAR", 1);
    auto s = load("strip_fan.gltf",
                  d.json(std::string("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1,"
                                     "\"mode\":5},{\"attributes\":{\"POSITION\":0},\"mode\":6}]}],") +
                         kOneNode));
    ASSERT_TRUE(s) << s.error().message;
    ASSERT_EQ(s->meshes.size(), 2u);
    ASSERT_EQ(s->instances.size(), 2u);
    // glTF 3.7.2.1: strip triangle i = {i, i+1+i%2, i+2-i%2}; fan triangle i = {i+1, i+2, 0}.
    EXPECT_EQ(s->meshes[0].indices, (std::vector<uint32_t>{0, 1, 2, 1, 3, 2, 2, 3, 4}));
    EXPECT_EQ(s->meshes[1].indices, (std::vector<uint32_t>{1, 2, 0, 2, 3, 0, 3, 4, 0}));
}

TEST(Gltf, TextureSlotsKeepStoredBytesAndFactors) {
    Doc d;
    d.add(triangle(), kF32, "VEC3", 3);
    d.add(std::vector<float>{0, 0, 1, 0, 0, 1}, kF32, "VEC2", 2);
    const std::string material =
        "{\"pbrMetallicRoughness\":{\"baseColorFactor\":[0.5,0.25,1,0.75],\"metallicFactor\":0.3,"
        "\"roughnessFactor\":0.6,\"baseColorTexture\":{\"index\":0},\"metallicRoughnessTexture\":{\"index\":1}},"
        "\"normalTexture\":{\"index\":1,\"scale\":0.5},\"occlusionTexture\":{\"index\":1,\"strength\":0.25},"
        "\"emissiveTexture\":{\"index\":0},\"emissiveFactor\":[1,0.5,0],\"alphaMode\":\"MASK\",\"alphaCutoff\":0.4,"
        "\"doubleSided\":true,\"extensions\":{\"KHR_materials_emissive_strength\":{\"emissiveStrength\":4},"
        "\"KHR_materials_specular\":{\"specularFactor\":0.5,\"specularColorFactor\":[1,0.5,0.25],"
        "\"specularTexture\":{\"index\":1},\"specularColorTexture\":{\"index\":0}}}}";
    auto s =
        load("materials.gltf",
             d.json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"TEXCOORD_0\":1},"
                    "\"material\":0}]}],\"materials\":[" +
                    material +
                    "],\"textures\":[{\"source\":0,\"sampler\":0},{\"source\":1}],"
                    "\"samplers\":[{\"magFilter\":9728,\"minFilter\":9985,\"wrapS\":33071,\"wrapT\":33648}],"
                    "\"images\":[{\"uri\":\"" +
                    pngUri(200, 100, 50, 255) + "\"},{\"uri\":\"" + pngUri(10, 20, 30, 40) + "\"}]," +
                    "\"extensionsUsed\":[\"KHR_materials_emissive_strength\",\"KHR_materials_specular\"]," + kOneNode));
    ASSERT_TRUE(s) << s.error().message;
    const penumbra::Material& m = s->materials[0];
    // sRGB slots (base colour, emissive, specular colour) use image 0, linear slots image 1.
    EXPECT_EQ(m.baseColorTexture.image, 0);
    EXPECT_EQ(m.emissiveTexture.image, 0);
    EXPECT_EQ(m.specularColorTexture.image, 0);
    EXPECT_EQ(m.metallicRoughnessTexture.image, 1);
    EXPECT_EQ(m.normalTexture.image, 1);
    EXPECT_EQ(m.occlusionTexture.image, 1);
    EXPECT_EQ(m.specularTexture.image, 1);
    // The stored bytes, not linearised: colour space is the slot's business.
    EXPECT_EQ(s->images[0].rgba8, (std::vector<uint8_t>{200, 100, 50, 255}));
    EXPECT_EQ(s->images[1].rgba8, (std::vector<uint8_t>{10, 20, 30, 40}));
    EXPECT_EQ(m.baseColorFactor, glm::vec4(0.5f, 0.25f, 1.0f, 0.75f));
    EXPECT_FLOAT_EQ(m.metallicFactor, 0.3f);
    EXPECT_FLOAT_EQ(m.roughnessFactor, 0.6f);
    EXPECT_FLOAT_EQ(m.normalScale, 0.5f);
    EXPECT_FLOAT_EQ(m.occlusionStrength, 0.25f);
    EXPECT_EQ(m.emissiveFactor, glm::vec3(1.0f, 0.5f, 0.0f));
    EXPECT_FLOAT_EQ(m.emissiveStrength, 4.0f);
    EXPECT_FLOAT_EQ(m.specularFactor, 0.5f);
    EXPECT_EQ(m.specularColorFactor, glm::vec3(1.0f, 0.5f, 0.25f));
    EXPECT_EQ(m.alphaMode, penumbra::AlphaMode::Mask);
    EXPECT_FLOAT_EQ(m.alphaCutoff, 0.4f);
    EXPECT_TRUE(m.doubleSided);
    // Sampler 0 of the file is Scene sampler 1; a texture without sampler gets the default 0.
    ASSERT_EQ(s->samplers.size(), 2u);
    EXPECT_EQ(m.baseColorTexture.sampler, 1u);
    EXPECT_EQ(m.normalTexture.sampler, 0u);
    const penumbra::Sampler& sm = s->samplers[1];
    EXPECT_EQ(sm.magFilter, penumbra::FilterMode::Nearest);
    EXPECT_EQ(sm.minFilter, penumbra::FilterMode::Linear);
    EXPECT_EQ(sm.mipFilter, penumbra::FilterMode::Nearest);
    EXPECT_TRUE(sm.mipmaps);
    EXPECT_EQ(sm.wrapU, penumbra::WrapMode::ClampToEdge);
    EXPECT_EQ(sm.wrapV, penumbra::WrapMode::MirroredRepeat);
}

TEST(Gltf, TextureTransformAndDefaultMaterial) {
    Doc d;
    d.add(triangle(), kF32, "VEC3", 3);
    d.add(std::vector<uint8_t>{0, 0, 255, 0, 0, 255}, kU8, "VEC2", 2, ",\"normalized\":true");
    d.add(std::vector<uint8_t>{255, 0, 0, 0, 255, 0, 0, 0, 255}, kU8, "VEC3", 3, ",\"normalized\":true");
    const std::string tt = "\"extensions\":{\"KHR_texture_transform\":{\"offset\":[0.5,0.25],\"rotation\":1.5,"
                           "\"scale\":[2,3],\"texCoord\":1}}";
    auto s = load("transform.gltf",
                  d.json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"TEXCOORD_0\":1,"
                         "\"TEXCOORD_1\":1,\"COLOR_0\":2},\"material\":0},{\"attributes\":{\"POSITION\":0}}]}],"
                         "\"materials\":[{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0," +
                         tt + "}}}],\"textures\":[{\"source\":0}],\"images\":[{\"uri\":\"" + pngUri(1, 2, 3, 4) +
                         "\"}],\"extensionsUsed\":[\"KHR_texture_transform\"]," + kOneNode));
    ASSERT_TRUE(s) << s.error().message;
    const penumbra::TextureRef& t = s->materials[0].baseColorTexture;
    EXPECT_EQ(t.transform.offset, glm::vec2(0.5f, 0.25f));
    EXPECT_FLOAT_EQ(t.transform.rotation, 1.5f);
    EXPECT_EQ(t.transform.scale, glm::vec2(2.0f, 3.0f));
    EXPECT_EQ(t.texCoord, 1u);
    // Normalized u8 UVs and VEC3 colours (alpha 1).
    EXPECT_EQ(s->meshes[0].uv0[1], glm::vec2(1.0f, 0.0f));
    EXPECT_EQ(s->meshes[0].colors[0], glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
    // The primitive without material gets the glTF default material (white, metallic 1).
    ASSERT_EQ(s->materials.size(), 2u);
    EXPECT_EQ(s->meshes[1].material, 1u);
    EXPECT_EQ(s->materials[1].baseColorFactor, glm::vec4(1.0f));
}

TEST(Gltf, PunctualLightsFromTransformedNodes) {
    const std::string rotX = "[" + std::to_string(-kHalfSqrt2) + ",0,0," + std::to_string(kHalfSqrt2) + "]";
    const std::string lights =
        "\"extensions\":{\"KHR_lights_punctual\":{\"lights\":[{\"type\":\"directional\",\"intensity\":3,"
        "\"color\":[1,0.5,0.25]},{\"type\":\"point\",\"intensity\":100,\"range\":20},{\"type\":\"spot\","
        "\"intensity\":50,\"spot\":{\"innerConeAngle\":0.2,\"outerConeAngle\":0.6}}]}},"
        "\"extensionsUsed\":[\"KHR_lights_punctual\"]";
    const std::string light = "\"extensions\":{\"KHR_lights_punctual\":{\"light\":";
    const std::string nodes = "\"nodes\":[{\"mesh\":0},{\"rotation\":" + rotX + "," + light +
                              "0}}},{\"translation\":[10,0,0],\"children\":[3]},{\"translation\":[1,2,3]," + light +
                              "1}}},{\"translation\":[0,5,0],\"rotation\":" + rotX + "," + light + "2}}}]";
    Doc d;
    d.add(triangle(), kF32, "VEC3", 3);
    auto s = load("lights.gltf", d.json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}]," + nodes +
                                        ",\"scenes\":[{\"nodes\":[0,1,2,4]}]," + lights));
    ASSERT_TRUE(s) << s.error().message;
    ASSERT_EQ(s->lights.size(), 3u);
    const auto& sun = s->lights[0];
    EXPECT_EQ(sun.type, penumbra::LightType::Directional);
    EXPECT_FLOAT_EQ(sun.intensity, 3.0f);
    expectVec(sun.color, {1, 0.5f, 0.25f});
    expectVec(sun.direction, {0, -1, 0}); // local -Z turned -90 degrees about X
    const auto& point = s->lights[1];
    EXPECT_EQ(point.type, penumbra::LightType::Point);
    expectVec(point.position, {11, 2, 3});
    EXPECT_FLOAT_EQ(point.range, 20.0f);
    EXPECT_FLOAT_EQ(point.intensity, 100.0f);
    const auto& spot = s->lights[2];
    EXPECT_EQ(spot.type, penumbra::LightType::Spot);
    expectVec(spot.position, {0, 5, 0});
    expectVec(spot.direction, {0, -1, 0});
    EXPECT_FLOAT_EQ(spot.innerConeAngle, 0.2f);
    EXPECT_FLOAT_EQ(spot.outerConeAngle, 0.6f);
}

TEST(Gltf, CamerasInTraversalOrderFromRotatedNodes) {
    const std::string rotY = "[0," + std::to_string(kHalfSqrt2) + ",0," + std::to_string(kHalfSqrt2) + "]";
    const std::string cams = "\"cameras\":[{\"name\":\"second\",\"type\":\"perspective\",\"perspective\":"
                             "{\"yfov\":0.5,\"znear\":0.1,\"zfar\":50}},{\"name\":\"first\",\"type\":\"perspective\","
                             "\"perspective\":{\"yfov\":0.7,\"znear\":0.2}},{\"type\":\"orthographic\","
                             "\"orthographic\":{\"xmag\":1,\"ymag\":1,\"znear\":0.1,\"zfar\":10}}]";
    Doc d;
    d.add(triangle(), kF32, "VEC3", 3);
    const std::string nodes = "\"nodes\":[{\"mesh\":0},{\"camera\":1,\"translation\":[0,1,5],\"rotation\":" + rotY +
                              "},{\"camera\":0},{\"camera\":2}],\"scenes\":[{\"nodes\":[0,1,2,3]}]";
    testing::internal::CaptureStderr();
    auto s = load("cameras.gltf",
                  d.json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}]," + nodes + "," + cams));
    const std::string err = testing::internal::GetCapturedStderr();
    ASSERT_TRUE(s) << s.error().message;
    ASSERT_EQ(s->cameras.size(), 2u); // the orthographic one is skipped, with a warning
    EXPECT_NE(err.find("camera 2 is orthographic; skipped"), std::string::npos) << err;
    const auto& c = s->cameras[0];
    EXPECT_EQ(c.name, "first");
    expectVec(c.position, {0, 1, 5});
    expectVec(c.target - c.position, {-1, 0, 0}); // -Z turned 90 degrees about +Y
    expectVec(c.up, {0, 1, 0});
    EXPECT_FLOAT_EQ(c.yFov, 0.7f);
    EXPECT_FLOAT_EQ(c.zNear, 0.2f);
    EXPECT_TRUE(std::isfinite(c.zFar) && c.zFar >= 1.0e4f); // infinite: a large finite far plane
    EXPECT_EQ(s->cameras[1].name, "second");
    EXPECT_FLOAT_EQ(s->cameras[1].zFar, 50.0f);
}

TEST(Gltf, NoCameraGivesFramingCamera) {
    auto s = load("no_camera.gltf", triangleDoc());
    ASSERT_TRUE(s) << s.error().message;
    ASSERT_EQ(s->cameras.size(), 1u);
    EXPECT_EQ(s->cameras[0].name, "framing camera");
}

TEST(Gltf, ExtensionsRequiredRefusedUsedWarned) {
    auto bad = load("required.gltf", triangleDoc("", ",\"extensionsUsed\":[\"KHR_draco_mesh_compression\"],"
                                                     "\"extensionsRequired\":[\"KHR_draco_mesh_compression\"]"));
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().message.find("required.gltf: requires extension KHR_draco_mesh_compression"),
              std::string::npos)
        << bad.error().message;
    testing::internal::CaptureStderr();
    auto ok = load("optional.gltf", triangleDoc("", ",\"extensionsUsed\":[\"EXT_unknown_thing\"]"));
    const std::string err = testing::internal::GetCapturedStderr();
    ASSERT_TRUE(ok) << ok.error().message;
    EXPECT_NE(err.find("penumbra: warning: "), std::string::npos);
    EXPECT_NE(err.find("optional.gltf: extension EXT_unknown_thing is not supported; ignored\n"), std::string::npos)
        << err;
}

TEST(Gltf, BinaryGlbLoads) {
    Doc d;
    d.add(triangle(), kF32, "VEC3", 3);
    d.add(std::vector<uint32_t>{0, 1, 2}, kU32, "SCALAR", 1);
    const std::string json = d.json(
        std::string("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1}]}],") + kOneNode, "");
    auto s = load("binary.glb", glb(json, d.bin));
    ASSERT_TRUE(s) << s.error().message;
    expectVec(s->meshes[0].positions[2], {0, 1, 0});
    EXPECT_EQ(s->meshes[0].indices, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(Gltf, ExternalBinAndPngBesideTheFile) {
    Doc d;
    d.add(triangle(), kF32, "VEC3", 3);
    d.add(std::vector<float>{0, 0, 1, 0, 0, 1}, kF32, "VEC2", 2);
    writeFile("external/mesh data.bin", d.bin);
    writeFile("external/tex.png", png(9, 8, 7, 6));
    auto s = load("external/scene.gltf",
                  d.json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"TEXCOORD_0\":1},"
                         "\"material\":0}]}],\"materials\":[{\"pbrMetallicRoughness\":{\"baseColorTexture\":"
                         "{\"index\":0}}}],\"textures\":[{\"source\":0}],\"images\":[{\"uri\":\"tex.png\"}]," +
                             std::string(kOneNode),
                         "mesh%20data.bin"));
    ASSERT_TRUE(s) << s.error().message;
    ASSERT_EQ(s->images.size(), 1u);
    EXPECT_EQ(s->images[0].rgba8, (std::vector<uint8_t>{9, 8, 7, 6}));
    EXPECT_EQ(s->images[0].name, "tex.png");
}
