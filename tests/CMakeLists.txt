# The test suite: unit (CPU only), vk (device-level), render (images), cli (end to end).
# Every test that touches Vulkan runs with the validation layer on and fails on any
# message; LP_NATIVE_VECTOR_WIDTH pins lavapipe's SIMD width (and subgroup size) so
# images are bit-repeatable on any x86 CPU.
find_package(GTest REQUIRED)
include(GoogleTest)

set(PENUMBRA_TEST_OUTPUT_DIR ${PROJECT_SOURCE_DIR}/build/test-output)
# Environment for every test process. The GPU test main also pins LP_NATIVE_VECTOR_WIDTH
# itself (unless set), so a test binary run by hand repeats the same bits. Sanitizer
# options are compiled into the executables (cmake/sanitizer_defaults.cpp).
set(PENUMBRA_TEST_ENV "PENUMBRA_VALIDATION=1;LP_NATIVE_VECTOR_WIDTH=256")

add_library(penumbra_test_support STATIC support/image_compare.cpp)
target_include_directories(penumbra_test_support PUBLIC support)
target_link_libraries(penumbra_test_support PUBLIC penumbra GTest::gtest)
target_compile_definitions(penumbra_test_support PUBLIC
  PENUMBRA_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  PENUMBRA_TEST_OUTPUT_DIR="${PENUMBRA_TEST_OUTPUT_DIR}"
  PENUMBRA_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

function(penumbra_test name)
  cmake_parse_arguments(ARG "GPU" "" "SOURCES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE penumbra_test_support penumbra_internal penumbra_cli
                                        penumbra_executable_defaults)
  if(ARG_GPU)
    target_sources(${name} PRIVATE support/gpu_test_main.cpp)
  else()
    target_link_libraries(${name} PRIVATE GTest::gtest_main)
  endif()
  target_compile_options(${name} PRIVATE ${PENUMBRA_WARNINGS})
  # gtest_discover_tests flattens list-valued properties, so only one variable goes here.
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES ENVIRONMENT "PENUMBRA_VALIDATION=1" TIMEOUT 600)
endfunction()

penumbra_test(penumbra_unit_tests SOURCES
  unit/range_allocator_test.cpp unit/device_select_test.cpp unit/metrics_test.cpp
  unit/image_io_test.cpp unit/env_map_formats_test.cpp unit/cli_options_test.cpp unit/settings_tables_test.cpp unit/recorder_test.cpp unit/ztest_test.cpp unit/scene_test.cpp
  unit/texture_prep_test.cpp unit/gltf_test.cpp unit/gltf_bad_input_test.cpp unit/environment_test.cpp
  unit/environment_orientation_test.cpp unit/bvh_test.cpp unit/ray_triangle_test.cpp unit/ray_offset_test.cpp unit/brdf_test.cpp
  unit/tangents_test.cpp unit/normal_mapping_test.cpp unit/cubemap_test.cpp unit/lens_test.cpp
  unit/env_sampling_test.cpp unit/env_sphere_test.cpp unit/brdf_sampling_test.cpp unit/emitters_test.cpp
  unit/random_test.cpp unit/tonemap_test.cpp unit/camera_control_test.cpp ${PROJECT_SOURCE_DIR}/samples/viewer/camera_control.cpp)
target_include_directories(penumbra_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/samples/viewer) # the viewer's cameras
# The unit tests write EXR files of every layout with OpenEXR itself.
target_link_libraries(penumbra_unit_tests PRIVATE PkgConfig::OPENEXR)
# Test kernels: the shared headers compiled as GLSL (for reflection), the ray-buffer BVH
# trace (also timed by penumbra-bench) and its small-stack twin, and the BRDF evaluator.
penumbra_add_shaders(penumbra_test_shaders shaders/environment_check.comp shaders/bvh_trace.comp
                     shaders/bvh_trace_stack4.comp shaders/brdf_check.comp
                     shaders/lens_check.comp shaders/env_sampling_check.comp shaders/env_sphere_check.comp
                     shaders/brdf_sampling_check.comp shaders/random_check.comp
                     shaders/material_sample_check.comp shaders/brdf_lobe_samples.comp shaders/tonemap_check.comp)
penumbra_test(penumbra_vk_tests GPU SOURCES vk/validation_test.cpp vk/struct_layout_test.cpp vk/memory_test.cpp
  vk/bvh_trace_test.cpp vk/brdf_gpu_test.cpp vk/env_cube_test.cpp vk/lens_gpu_test.cpp
  vk/env_sampling_gpu_test.cpp vk/env_sphere_gpu_test.cpp vk/brdf_hard_cases_test.cpp
  vk/brdf_chi_square_test.cpp vk/tonemap_gpu_test.cpp vk/exposure_gpu_test.cpp)
target_link_libraries(penumbra_vk_tests PRIVATE penumbra_test_shaders)
penumbra_test(penumbra_render_tests GPU SOURCES render/render_test.cpp render/texture_test.cpp render/lighting_test.cpp
              render/normal_map_test.cpp render/normal_strategy_test.cpp render/raster_test.cpp render/encoding_test.cpp
              render/path_trace_test.cpp render/wavefront_test.cpp render/progress_callback_test.cpp render/dof_test.cpp render/progressive_test.cpp render/geometry_hard_cases_test.cpp
              render/environment_render_test.cpp render/features_test.cpp render/host_device_test.cpp
              render/device_fault_test.cpp render/soak_test.cpp render/exposure_render_test.cpp
              render/async_frames_test.cpp)

# The product scene (tests/data/product): loads as a normal-mapped, 2048-texel asset and renders
# validation-clean. Its own binary: it only reads the scene and renders one small frame.
penumbra_test(penumbra_product_scene_tests GPU SOURCES render/product_scene_test.cpp)

foreach(case bad-out-dir negative-width unknown-option bad-extension bad-device bad-camera scene missing-scene
             corrupt-scene env-map env-damaged env-hdr env-hdr-damaged env-conflict env-bad-color help version
             progress quiet cancel list-devices stats exr
             debug-view bad-debug-view bad-quality reference hybrid bad-max-depth bad-sampling bad-blades
             dof-gather bad-focus-at focus-at-sky bad-dof env-sphere bad-env-sampling
             bad-clamp explain explain-json bad-force-effect bad-limit limit-hit fault-oom
             fault-device-lost exposure-auto bad-exposure)
  add_test(NAME cli.${case}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:penumbra-render> ${case}
            ${PENUMBRA_TEST_OUTPUT_DIR}/cli)
  set_tests_properties(cli.${case} PROPERTIES ENVIRONMENT "${PENUMBRA_TEST_ENV}" TIMEOUT 120)
endforeach()

# Every program's --help and --version (and penumbra-bench's subcommands' --help).
foreach(program penumbra-render penumbra-viewer penumbra-bench penumbra-integration)
  if(NOT TARGET ${program})
    continue()
  endif()
  set(subcommands "")
  if(program STREQUAL "penumbra-bench")
    set(subcommands bvh load passes pt accuracy soak)
  endif()
  add_test(NAME cli.help-version.${program}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/help_version_test.sh $<TARGET_FILE:${program}> ${program}
            ${PENUMBRA_TEST_OUTPUT_DIR}/cli ${subcommands})
  set_tests_properties(cli.help-version.${program} PROPERTIES ENVIRONMENT "${PENUMBRA_TEST_ENV}" TIMEOUT 120)
endforeach()

# penumbra-bench accuracy's short mode (tiny image, few points): every spp curve monotone
# within noise, the unbiased ones falling, every skipped effect bit-identical when forced on.
if(TARGET penumbra-bench)
  add_test(NAME bench.accuracy-short
    COMMAND penumbra-bench accuracy --short --check --out ${PENUMBRA_TEST_OUTPUT_DIR}/accuracy-short)
  set_tests_properties(bench.accuracy-short PROPERTIES ENVIRONMENT "${PENUMBRA_TEST_ENV}" TIMEOUT 600)
endif()

# penumbra-bench passes: its one-line errors, --scene with --env at one size, and --vs-filament
# against a stand-in for scripts/filament-reference.sh's folder (no Filament needed).
if(TARGET penumbra-bench)
  foreach(case bad-flag bad-size width-alone missing-scene missing-env no-filament-dir scene vs-filament)
    add_test(NAME bench.passes.${case}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/bench_passes_test.sh $<TARGET_FILE:penumbra-bench>
              $<TARGET_FILE:penumbra-render> ${case} ${PENUMBRA_TEST_OUTPUT_DIR}/cli)
    set_tests_properties(bench.passes.${case} PROPERTIES ENVIRONMENT "${PENUMBRA_TEST_ENV}" TIMEOUT 120)
  endforeach()
endif()

# penumbra-viewer under Xvfb (xvfb-run): its screenshots against penumbra-render's images,
# a resize and bad files dropped mid-run, a bad flag.
if(TARGET penumbra-viewer)
  add_executable(penumbra-image-diff viewer/image_diff.cpp)
  target_link_libraries(penumbra-image-diff PRIVATE penumbra_test_support penumbra_executable_defaults)
  target_compile_options(penumbra-image-diff PRIVATE ${PENUMBRA_WARNINGS})
  foreach(case matches-render pow22 data-view resize-and-bad-drop env-sliders bad-flag)
    add_test(NAME viewer.${case}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer_test.sh $<TARGET_FILE:penumbra-viewer>
              $<TARGET_FILE:penumbra-render> $<TARGET_FILE:penumbra-image-diff> ${case}
              ${PENUMBRA_TEST_OUTPUT_DIR}/viewer)
    # One at a time: xvfb-run -a picks a free display number, racily when two start at once.
    set_tests_properties(viewer.${case} PROPERTIES ENVIRONMENT "${PENUMBRA_TEST_ENV}" TIMEOUT 300 RESOURCE_LOCK xvfb)
  endforeach()
endif()

# A host application that owns its Vulkan device, in-tree and through find_package.
add_subdirectory(integration)

# Every committed fuzz seed and regression input through its loader: a clean one-line error
# or a scene, under 5 s and 1 GiB each (tests/fuzz; `make fuzz` runs the fuzzers themselves).
include(fuzz/inputs.cmake)
