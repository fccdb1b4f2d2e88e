# penumbra-integration: a host application that owns its Vulkan instance and device and
# lends them to Penumbra. In Penumbra's tree (samples/CMakeLists.txt) it links the engine
# target as it is; on its own it finds an installed Penumbra, as any host would:
#   cmake -S samples/integration -B build/integration -DCMAKE_PREFIX_PATH=<install prefix>
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR) # configured alone, not by Penumbra's tree
  cmake_minimum_required(VERSION 3.22)
  project(PenumbraIntegration LANGUAGES CXX)
endif()
if(NOT TARGET Penumbra::penumbra)
  find_package(Penumbra 0.1 REQUIRED) # also finds Vulkan, which the host calls itself
endif()

add_executable(penumbra-integration main.cpp host_vulkan.cpp)
target_link_libraries(penumbra-integration PRIVATE Penumbra::penumbra Vulkan::Vulkan)
if(TARGET penumbra_executable_defaults) # in Penumbra's tree: its warnings and the asan build's defaults
  target_link_libraries(penumbra-integration PRIVATE penumbra_executable_defaults)
  target_compile_options(penumbra-integration PRIVATE ${PENUMBRA_WARNINGS})
endif()
