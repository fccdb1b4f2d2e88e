add_subdirectory(render)
add_subdirectory(bench)
# The interactive viewer needs GLFW and Dear ImGui (Debian libglfw3-dev, libimgui-dev).
add_subdirectory(viewer)
