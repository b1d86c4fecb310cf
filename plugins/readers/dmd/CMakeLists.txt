# The DM reader (issue 3). The record parser and the mapping to CMD live in
# a static library so that the tests, the benchmark and the fuzz target use
# exactly the code the plugin runs.
add_library(cmd_dmd_impl STATIC dm_format.cpp dm_dataset.cpp dm_terrain.cpp)
target_link_libraries(cmd_dmd_impl PUBLIC cmdhub_core)
target_include_directories(cmd_dmd_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(cmd_dmd_impl PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(cmd_dmd_impl PRIVATE -Wall -Wextra)

cmd_add_plugin(KIND reader NAME dmd SOURCES dmd_reader.cpp LIBRARIES cmd_dmd_impl)

if(CMDHUB_BUILD_TESTS)
  cmd_add_test(NAME dmd_test SOURCES test/dmd_test.cpp LIBRARIES cmd_dmd_impl LABELS dmd TIMEOUT 120)
  add_dependencies(dmd_test cmd_reader_dmd)
  target_compile_definitions(dmd_test PRIVATE CMDHUB_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # libFuzzer target, built with clang by fuzz/run.sh (bounded run, CI).
  find_program(CMDHUB_CLANGXX NAMES clang++-14 clang++)
  if(CMDHUB_CLANGXX)
    add_test(NAME dmd_fuzz COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run.sh 20
             ${CMAKE_CURRENT_BINARY_DIR}/fuzz)
    set_tests_properties(dmd_fuzz PROPERTIES LABELS "fuzz;long" TIMEOUT 300
                         ENVIRONMENT "CXX_FUZZ=${CMDHUB_CLANGXX}")
  endif()
endif()

if(CMDHUB_BUILD_BENCH)
  add_executable(dmd_bench bench/dmd_bench.cpp)
  target_link_libraries(dmd_bench PRIVATE cmd_dmd_impl)
  target_compile_definitions(dmd_bench PRIVATE CMDHUB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
