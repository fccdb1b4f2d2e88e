# libFuzzer targets for the two hostile-input paths: glTF (.gltf and .glb) and EXR (make fuzz;
# tests/fuzz/README.md). Added last by the top-level CMakeLists.txt when PENUMBRA_FUZZ is on,
# so every target defined before is instrumented here: compiled for coverage (fuzzer-no-link)
# under ASan and UBSan, the engine included. Only the fuzz targets link libFuzzer itself.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "PENUMBRA_FUZZ needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
                      "use the fuzz preset (cmake --preset fuzz) after scripts/install-deps.sh --fuzz")
endif()

set(PENUMBRA_FUZZ_COMPILE_OPTIONS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                                  -fno-omit-frame-pointer)
set(PENUMBRA_FUZZ_SANITIZERS -fsanitize=address,undefined)

# Every compiled target of the tree (this folder's are not defined yet).
function(penumbra_fuzz_collect_targets dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    penumbra_fuzz_collect_targets(${sub} more)
    list(APPEND targets ${more})
  endforeach()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()

penumbra_fuzz_collect_targets(${PROJECT_SOURCE_DIR} all_targets)
foreach(t IN LISTS all_targets)
  get_target_property(type ${t} TYPE)
  if(type MATCHES "^(STATIC_LIBRARY|OBJECT_LIBRARY|SHARED_LIBRARY|MODULE_LIBRARY|EXECUTABLE)$")
    target_compile_options(${t} PRIVATE ${PENUMBRA_FUZZ_COMPILE_OPTIONS})
  endif()
  # Executables and shared objects outside this folder link the runtimes too (the fuzz
  # preset builds only the fuzzers and what they need; see penumbra_fuzz_engine below).
  if(type MATCHES "^(SHARED_LIBRARY|MODULE_LIBRARY|EXECUTABLE)$")
    target_link_options(${t} PRIVATE ${PENUMBRA_FUZZ_SANITIZERS})
  endif()
endforeach()

# The engine as the fuzz targets link it: libpenumbra's own sources and flags, less
# src/render/renderer.cpp. Clang 14 does not implement C++20's parenthesised aggregate
# initialisation (P0960, clang 16), which shaders/shared/ray_triangle.h uses for GLSL's
# constructor syntax (RayShear(...) at line 44, TriangleHit(...) at lines 50 and 87); GCC 12
# does. Nothing on the loaders' paths calls into the renderer, so the static link misses nothing.
get_target_property(engine_sources penumbra SOURCES)
list(FILTER engine_sources EXCLUDE REGEX "src/render/renderer\\.cpp$")
list(TRANSFORM engine_sources PREPEND ${PROJECT_SOURCE_DIR}/engine/ REGEX "^[^/]")
# Debian ships tinygltf and stb as shared libraries built without coverage or sanitizers;
# here they are compiled from the same Debian headers instead (tinygltf_impl.cpp,
# stb_impl.cpp), so the parsers that read the hostile bytes first are instrumented too.
# OpenEXR stays Debian's library: its -dev package has no sources (README.md).
add_library(penumbra_fuzz_third_party STATIC tinygltf_impl.cpp stb_impl.cpp)
target_include_directories(penumbra_fuzz_third_party SYSTEM
  PUBLIC $<TARGET_PROPERTY:TinyGLTF::TinyGLTF,INTERFACE_INCLUDE_DIRECTORIES>
         $<TARGET_PROPERTY:PkgConfig::STB,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_options(penumbra_fuzz_third_party PRIVATE ${PENUMBRA_FUZZ_COMPILE_OPTIONS})
get_target_property(engine_libraries penumbra LINK_LIBRARIES)
list(REMOVE_ITEM engine_libraries TinyGLTF::TinyGLTF PkgConfig::STB)
add_library(penumbra_fuzz_engine STATIC ${engine_sources})
target_include_directories(penumbra_fuzz_engine PUBLIC ${PROJECT_SOURCE_DIR}/engine/include
                                                PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
target_link_libraries(penumbra_fuzz_engine PUBLIC ${engine_libraries} penumbra_fuzz_third_party)
target_compile_options(penumbra_fuzz_engine PRIVATE ${PENUMBRA_WARNINGS} ${PENUMBRA_FUZZ_COMPILE_OPTIONS})
target_compile_features(penumbra_fuzz_engine PUBLIC cxx_std_20)

# One fuzz target: its source, the engine, libFuzzer's main.
function(penumbra_fuzzer name)
  add_executable(${name} ${name}.cpp fuzz_support.cpp fuzz_target.cpp)
  target_link_libraries(${name} PRIVATE penumbra_fuzz_engine)
  target_compile_options(${name} PRIVATE ${PENUMBRA_FUZZ_COMPILE_OPTIONS} ${PENUMBRA_WARNINGS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()

penumbra_fuzzer(fuzz_gltf)
penumbra_fuzzer(fuzz_exr)
add_custom_target(penumbra_fuzzers)
add_dependencies(penumbra_fuzzers fuzz_gltf fuzz_exr)

# Writes the generated seeds of the corpora (README.md says how). Not part of make fuzz: the
# corpora are committed, this only regenerates them.
add_executable(penumbra-fuzz-seeds make_seeds.cpp)
target_link_libraries(penumbra-fuzz-seeds PRIVATE penumbra_fuzz_engine PkgConfig::OPENEXR)
target_compile_options(penumbra-fuzz-seeds PRIVATE ${PENUMBRA_FUZZ_COMPILE_OPTIONS} ${PENUMBRA_WARNINGS})
target_link_options(penumbra-fuzz-seeds PRIVATE ${PENUMBRA_FUZZ_SANITIZERS})
