add_subdirectory(render)
add_subdirectory(bench)
# The interactive viewer needs GLFW and Dear ImGui (Debian libglfw3-dev, libimgui-dev).
add_subdirectory(viewer)
# A host application that owns its Vulkan device and embeds Penumbra (also built alone
# against an installed Penumbra: find_package(Penumbra)).
add_subdirectory(integration)
