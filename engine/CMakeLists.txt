# libpenumbra: the engine. Public headers in include/penumbra; everything else private.
add_library(penumbra STATIC
  src/accel/bvh.cpp
  src/accel/bvh_flatten.cpp
  src/features/feature_set.cpp
  src/settings/settings.cpp
  src/vk/check.cpp
  src/vk/commands.cpp
  src/vk/context.cpp
  src/vk/device_select.cpp
  src/vk/faults.cpp
  src/vk/memory.cpp
  src/vk/pipeline.cpp
  src/vk/recorder.cpp
  src/vk/resources.cpp
  src/vk/timestamps.cpp
  src/vk/upload.cpp
  src/io/exr.cpp
  src/io/file_util.cpp
  src/io/hdr.cpp
  src/io/metrics.cpp
  src/io/png.cpp
  src/scene/demo_scene.cpp
  src/scene/environment.cpp
  src/scene/gltf_accessors.cpp
  src/scene/gltf_files.cpp
  src/scene/gltf_loader.cpp
  src/scene/gltf_materials.cpp
  src/scene/gltf_meshes.cpp
  src/scene/gltf_nodes.cpp
  src/scene/materials.cpp
  src/scene/mikktspace.cpp
  src/scene/procedural_meshes.cpp
  src/scene/scene.cpp
  src/scene/tangents.cpp
  src/scene/world_triangles.cpp
  src/precompute/alias_table.cpp
  src/precompute/dfg_table.cpp
  src/precompute/emitters.cpp
  src/precompute/env_distribution.cpp
  src/precompute/env_sphere.cpp
  src/precompute/irradiance.cpp
  src/precompute/texture_prep.cpp
  src/precompute/view.cpp
  src/render/bvh_trace_kernel.cpp
  src/render/environment_map.cpp
  src/render/frame_submission.cpp
  src/render/frame_targets.cpp
  src/render/gpu_bvh.cpp
  src/render/gpu_scene.cpp
  src/render/passes/deferred.cpp
  src/render/passes/dof_gather.cpp
  src/render/passes/exposure.cpp
  src/render/passes/encode.cpp
  src/render/passes/env_cube.cpp
  src/render/passes/gbuffer.cpp
  src/render/passes/path_trace.cpp
  src/render/passes/wavefront.cpp
  src/render/passes/prefilter.cpp
  src/render/renderer.cpp
  src/render/scene_resources.cpp
  src/render/texture_set.cpp
  src/render/variants.cpp
  src/render/version.cpp)
# In-tree and installed consumers spell it the same (cmake/PenumbraInstall.cmake exports it).
add_library(Penumbra::penumbra ALIAS penumbra)
target_include_directories(penumbra
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> # installed: INCLUDES DESTINATION
  PRIVATE src)
# Vulkan is public: penumbra/vulkan_host.h includes vulkan/vulkan.h. The private libraries
# still reach a consumer's link line (a static library); PenumbraConfig.cmake finds them. The
# embedded SPIR-V and the shared shader headers are needed to compile the engine only.
target_link_libraries(penumbra
  PUBLIC glm::glm Vulkan::Vulkan
  PRIVATE $<BUILD_INTERFACE:penumbra_shaders> $<BUILD_INTERFACE:penumbra_shared_headers> PkgConfig::OPENEXR
          PkgConfig::STB TinyGLTF::TinyGLTF Threads::Threads)
target_compile_options(penumbra PRIVATE ${PENUMBRA_WARNINGS})
# penumbra::version() (src/render/version.cpp): the project's version.
set_source_files_properties(src/render/version.cpp PROPERTIES COMPILE_DEFINITIONS
                            PENUMBRA_VERSION_STRING="${PROJECT_VERSION}")
target_compile_features(penumbra PUBLIC cxx_std_20) # the public headers are C++20
# A sanitized engine (PENUMBRA_SANITIZE) needs the sanitizer runtimes in whatever links it. In
# this tree add_link_options already adds them; an installed consumer gets them from the
# exported target, so any host links the asan build without knowing it is one.
if(PENUMBRA_SANITIZE)
  target_link_options(penumbra INTERFACE $<INSTALL_INTERFACE:-fsanitize=address,undefined>)
endif()
# Engine internals for white-box tests (vk, io, accel, render) without widening the public API.
add_library(penumbra_internal INTERFACE)
target_include_directories(penumbra_internal INTERFACE src)
target_link_libraries(penumbra_internal INTERFACE penumbra Vulkan::Vulkan penumbra_shaders penumbra_shared_headers)
