# Every pass shader, compiled to embedded SPIR-V at build time (cmake/Shaders.cmake).
penumbra_add_shaders(penumbra_shaders
  passes/gbuffer.vert
  passes/gbuffer.frag
  passes/deferred.comp
  passes/deferred_classify.comp
  passes/path_trace.comp
  passes/wavefront_start.comp
  passes/wavefront_extend.comp
  passes/wavefront_shade.comp
  passes/wavefront_shadow.comp
  passes/wavefront_escape.comp
  passes/wavefront_finish.comp
  passes/dof_gather.comp
  passes/exposure.comp
  passes/fullscreen.vert
  passes/encode.frag
  passes/env_cube.comp
  passes/cube_downsample.comp
  passes/env_prefilter.comp)
# The shared headers are also C++ headers.
add_library(penumbra_shared_headers INTERFACE)
target_include_directories(penumbra_shared_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(penumbra_shared_headers INTERFACE glm::glm)
