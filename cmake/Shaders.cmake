# Build-time GLSL -> SPIR-V. Each shader becomes a C header holding a uint32_t array
# (glslangValidator --vn), so the engine embeds its SPIR-V and never looks up files at
# run time. A shader error fails the build with glslang's file:line message; the depfile
# makes edits to included headers (shaders/shared, shaders/lib) rebuild what uses them.
#
#   penumbra_add_shaders(<target> <glsl files...>)
# creates an INTERFACE library <target> whose include path holds "<file name>.spv.h"
# defining `kSpirv_<file name as C identifier>`, e.g. raster.vert -> kSpirv_raster_vert.
function(penumbra_add_shaders target)
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/spirv)
  file(MAKE_DIRECTORY ${out_dir})
  set(outputs)
  foreach(src IN LISTS ARGN)
    get_filename_component(abs ${src} ABSOLUTE)
    get_filename_component(name ${src} NAME)
    string(MAKE_C_IDENTIFIER ${name} ident)
    set(out ${out_dir}/${name}.spv.h)
    add_custom_command(
      OUTPUT ${out}
      COMMAND ${GLSLANG_VALIDATOR} --quiet --target-env vulkan1.3 -g --spirv-val
              -I${PROJECT_SOURCE_DIR}/shaders
              --depfile ${out}.d --vn kSpirv_${ident} -o ${out} ${abs}
      DEPENDS ${abs}
      DEPFILE ${out}.d
      COMMENT "glslang ${name}"
      VERBATIM)
    list(APPEND outputs ${out})
  endforeach()
  add_custom_target(${target}_compile DEPENDS ${outputs})
  add_library(${target} INTERFACE)
  add_dependencies(${target} ${target}_compile)
  target_include_directories(${target} INTERFACE ${out_dir})
endfunction()
