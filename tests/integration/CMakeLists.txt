# A host that owns its Vulkan device (samples/integration): on the in-tree build, and built
# against an installed Penumbra through find_package.
set(PENUMBRA_INTEGRATION_OUT ${PENUMBRA_TEST_OUTPUT_DIR}/integration)
add_test(NAME integration.output-dir COMMAND ${CMAKE_COMMAND} -E make_directory ${PENUMBRA_INTEGRATION_OUT})
set_tests_properties(integration.output-dir PROPERTIES FIXTURES_SETUP integration-output)

# The host's image against Penumbra's own device, bit for bit, with the validation layer on
# the host's instance (synchronization validation included): any message fails.
add_test(NAME integration.host-device
  COMMAND penumbra-integration --check --out ${PENUMBRA_INTEGRATION_OUT}/host.png)
set_tests_properties(integration.host-device PROPERTIES ENVIRONMENT "${PENUMBRA_TEST_ENV}" TIMEOUT 120
                     FIXTURES_REQUIRED integration-output)

# cmake --install into a fresh prefix under the build tree, then samples/integration built
# alone against it with the same generator, build type and compiler.
add_test(NAME integration.find-package
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}/samples/integration
          "${CMAKE_GENERATOR}" "${CMAKE_BUILD_TYPE}" "${CMAKE_CXX_COMPILER}" "${PENUMBRA_SANITIZE}")
set_tests_properties(integration.find-package PROPERTIES ENVIRONMENT "${PENUMBRA_TEST_ENV}" TIMEOUT 600)
