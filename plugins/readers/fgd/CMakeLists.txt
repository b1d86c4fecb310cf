# The GSI Fundamental Geospatial Data reader (issue 18). The parser and the
# mapping to CMD live in a static library so that the tests, the benchmark
# and the fuzz target use exactly the code the plugin runs.
add_library(cmd_fgd_impl STATIC fgd_format.cpp fgd_dataset.cpp)
target_link_libraries(cmd_fgd_impl PUBLIC cmdhub_core)
target_include_directories(cmd_fgd_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(cmd_fgd_impl PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(cmd_fgd_impl PRIVATE -Wall -Wextra)

cmd_add_plugin(KIND reader NAME fgd SOURCES fgd_reader.cpp LIBRARIES cmd_fgd_impl)

if(CMDHUB_BUILD_TESTS)
  cmd_add_test(NAME fgd_test SOURCES test/fgd_test.cpp LIBRARIES cmd_fgd_impl LABELS fgd TIMEOUT 180)
  cmd_test_depends(fgd_test cmd_reader_fgd cmdconvert cmd_writer_cmd)
  # libFuzzer target, built with clang by fuzz/run.sh (bounded run, label fuzz).
  find_program(CMDHUB_CLANGXX NAMES clang++-14 clang++)
  if(CMDHUB_CLANGXX)
    add_test(NAME fgd_fuzz COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run.sh 20 ${CMAKE_CURRENT_BINARY_DIR}/fuzz)
    set_tests_properties(fgd_fuzz PROPERTIES LABELS "fuzz;long" TIMEOUT 300 ENVIRONMENT "CXX_FUZZ=${CMDHUB_CLANGXX}")
  endif()
endif()

if(CMDHUB_BUILD_BENCH)
  add_executable(fgd_bench bench/fgd_bench.cpp)
  target_link_libraries(fgd_bench PRIVATE cmd_fgd_impl)
  target_compile_definitions(fgd_bench PRIVATE CMDHUB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
