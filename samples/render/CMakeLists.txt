# penumbra-render: the offscreen command-line renderer.
add_library(penumbra_cli STATIC cli_options.cpp progress_line.cpp)
target_include_directories(penumbra_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(penumbra_cli PUBLIC penumbra)
target_compile_options(penumbra_cli PRIVATE ${PENUMBRA_WARNINGS})

add_executable(penumbra-render main.cpp)
target_link_libraries(penumbra-render PRIVATE penumbra_cli penumbra_executable_defaults)
target_compile_options(penumbra-render PRIVATE ${PENUMBRA_WARNINGS})
