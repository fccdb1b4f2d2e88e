// Penumbra's product scene (tests/data/product, scripts/make_product_scene.py), the textured
// glTF that `penumbra-bench passes --scene` and the Filament comparison time: it loads as an
// asset of that kind (five materials, each normal-mapped, 2048 x 2048 textures) and renders
// in raster quality under StageEnvLatLong.exr without a validation message and not black.
#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "gpu_test.h"
#include "penumbra/environment.h"
#include "penumbra/gltf.h"
#include "penumbra/renderer.h"

using namespace penumbra;

namespace {

class ProductScene : public test::GpuTest {};

} // namespace

TEST_F(ProductScene, LoadsNormalMappedMaterialsAndRendersInRaster) {
    auto scene = loadGltf(PENUMBRA_TEST_DATA_DIR "/product/product.gltf");
    ASSERT_TRUE(scene) << scene.error().message;
    ASSERT_EQ(scene->materials.size(), 5u);
    for (const Material& m : scene->materials)
        EXPECT_TRUE(m.normalTexture.present()) << m.name << " has no normal map";
    ASSERT_EQ(scene->images.size(), 10u);
    for (const Image& im : scene->images) {
        EXPECT_EQ(im.width, 2048u) << im.name;
        EXPECT_EQ(im.height, 2048u) << im.name;
    }
    ASSERT_FALSE(scene->cameras.empty());
    EXPECT_EQ(scene->cameras[0].name, "product shot");

    auto map = loadLatLongMap(PENUMBRA_TEST_DATA_DIR "/env/StageEnvLatLong.exr");
    ASSERT_TRUE(map) << map.error().message;
    scene->environment = map->environment;
    RenderSettings s;
    s.width = 96;
    s.height = 54;
    s.quality = Quality::Raster;
    s.readBackRadiance = false;
    auto out = test::renderer().render(*scene, s);
    ASSERT_TRUE(out) << out.error().message;
    // Not black, and not one colour: the label, the glaze, the leather and the sky differ.
    std::set<uint32_t> colours;
    uint32_t brightest = 0;
    for (size_t p = 0; p < out->display.pixelCount(); ++p) {
        const uint8_t* c = &out->display.pixels[p * 4];
        brightest = std::max({brightest, uint32_t(c[0]), uint32_t(c[1]), uint32_t(c[2])});
        colours.insert(uint32_t(c[0] >> 4) << 8 | uint32_t(c[1] >> 4) << 4 | uint32_t(c[2] >> 4));
    }
    EXPECT_GT(brightest, 128u);
    EXPECT_GT(colours.size(), 50u);
}
