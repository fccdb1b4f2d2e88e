# Penumbra: a Vulkan raster + compute path-tracing hybrid renderer.
# Top level: toolchain settings, dependencies, then one subdirectory per room.
cmake_minimum_required(VERSION 3.22)
project(Penumbra VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PENUMBRA_BUILD_TESTS "Build the test suite" ON)
option(PENUMBRA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PENUMBRA_WERROR "Treat compiler warnings as errors" OFF)
option(PENUMBRA_FUZZ "Build the libFuzzer targets (clang only; the whole build under ASan and UBSan)" OFF)

set(PENUMBRA_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wconversion -Wno-sign-conversion
  -Wno-missing-field-initializers) # VkXxx info{sType} value-initialises the rest: the Vulkan idiom
if(PENUMBRA_WERROR)
  list(APPEND PENUMBRA_WARNINGS -Werror)
endif()
if(PENUMBRA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# Linked into every Penumbra executable: sanitizer defaults in the asan build, nothing otherwise.
add_library(penumbra_executable_defaults INTERFACE)
if(PENUMBRA_SANITIZE)
  target_sources(penumbra_executable_defaults INTERFACE ${PROJECT_SOURCE_DIR}/cmake/sanitizer_defaults.cpp)
  target_link_libraries(penumbra_executable_defaults INTERFACE ${CMAKE_DL_LIBS})
endif()

find_package(Vulkan 1.3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OPENEXR REQUIRED IMPORTED_TARGET OpenEXR>=3.1)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED) # target TinyGLTF::TinyGLTF (Debian libtinygltf-dev)
find_package(Threads REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

include(cmake/Shaders.cmake)

add_subdirectory(shaders)
add_subdirectory(engine)
add_subdirectory(samples)

if(PENUMBRA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Last, so that it can instrument every target defined above (tests/fuzz/CMakeLists.txt).
if(PENUMBRA_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# cmake --install: the engine library, its headers and find_package(Penumbra).
include(cmake/PenumbraInstall.cmake)
