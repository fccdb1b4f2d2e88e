// The fuzz build's tinygltf 2.7 (with nlohmann::json), compiled from Debian's header
// (libtinygltf-dev, the route its README.Debian describes) in place of its shared
// libtinygltf, so that the fuzzers see the JSON and GLB parsers' coverage and ASan and UBSan
// check them. Same source and default macros as Debian's build.
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
