# penumbra-viewer: a GLFW window with a Vulkan swapchain on a device the viewer creates and
# lends to Penumbra (penumbra/vulkan_host.h), with a Dear ImGui overlay.
find_package(glfw3 3.3 QUIET)
pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
if(NOT glfw3_FOUND OR NOT IMGUI_FOUND)
  message(STATUS "penumbra-viewer: not built (needs libglfw3-dev and libimgui-dev)")
  return()
endif()

add_executable(penumbra-viewer main.cpp viewer.cpp swapchain.cpp camera_control.cpp overlay.cpp)
target_link_libraries(penumbra-viewer PRIVATE penumbra_cli Vulkan::Vulkan glfw PkgConfig::IMGUI
                                              penumbra_executable_defaults)
target_compile_options(penumbra-viewer PRIVATE ${PENUMBRA_WARNINGS})
