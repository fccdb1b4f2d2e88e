# penumbra-bench: benchmarks, not tests. `penumbra-bench bvh` measures the BVH (build, SAH
# cost, size, traversal on the Vulkan device) against Embree 3 on the CPU; `passes` the raster
# frame per pass; `pt` path tracing; `load` a glTF file's path to a BVH; `soak` long runs
# (memory, drift, counters). Embree is a bench-only dependency (libembree-dev): without it the
# bench is skipped, nothing else is.
find_package(embree 3 QUIET)
if(NOT embree_FOUND)
  message(STATUS "penumbra-bench skipped: Embree 3 not found (install libembree-dev; only the bench needs it)")
  return()
endif()
message(STATUS "penumbra-bench: Embree ${EMBREE_VERSION}")

# The bench times the same ray-buffer kernel the BVH tests check.
penumbra_add_shaders(penumbra_bench_shaders ${PROJECT_SOURCE_DIR}/tests/shaders/bvh_trace.comp)
add_executable(penumbra-bench main.cpp accuracy_bench.cpp svg_chart.cpp bvh_bench.cpp bench_scene.cpp embree_reference.cpp load_bench.cpp passes_bench.cpp
                              pt_bench.cpp soak_bench.cpp)
target_link_libraries(penumbra-bench PRIVATE penumbra_internal penumbra_bench_shaders embree Threads::Threads
                                             penumbra_executable_defaults)
target_compile_options(penumbra-bench PRIVATE ${PENUMBRA_WARNINGS})
# `soak` also loads the small glTF the tests use, from the source tree (--gltf overrides it).
set_source_files_properties(soak_bench.cpp PROPERTIES COMPILE_DEFINITIONS
                            PENUMBRA_SOAK_GLTF="${PROJECT_SOURCE_DIR}/tests/data/gltf/emissive_quad.gltf")

