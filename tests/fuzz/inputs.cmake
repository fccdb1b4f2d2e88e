# The committed fuzz inputs as a test of the normal (GCC) build: every file of
# tests/fuzz/corpus/<target>/ and tests/fuzz/regressions/<target>/ through the loader its fuzz
# target feeds (fuzz_inputs_test.cpp). Included from tests/CMakeLists.txt, after
# penumbra_test(); the inputs are listed when the test runs, so a new file needs no
# reconfigure. The fuzz targets themselves are the fuzz preset's (tests/fuzz/CMakeLists.txt).
penumbra_test(penumbra_fuzz_inputs_tests SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_inputs_test.cpp
              ${CMAKE_CURRENT_LIST_DIR}/fuzz_support.cpp)
target_include_directories(penumbra_fuzz_inputs_tests PRIVATE ${CMAKE_CURRENT_LIST_DIR})
target_compile_definitions(penumbra_fuzz_inputs_tests PRIVATE PENUMBRA_FUZZ_DIR="${CMAKE_CURRENT_LIST_DIR}")
