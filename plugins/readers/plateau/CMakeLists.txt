# The PLATEAU CityGML reader (issue 18). The parser and the
# mapping to CMD live in a static library so that the tests, the benchmark
# and the fuzz target use exactly the code the plugin runs.
add_library(cmd_plateau_impl STATIC plateau_format.cpp plateau_dataset.cpp)
target_link_libraries(cmd_plateau_impl PUBLIC cmdhub_core)
target_include_directories(cmd_plateau_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(cmd_plateau_impl PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(cmd_plateau_impl PRIVATE -Wall -Wextra)

cmd_add_plugin(KIND reader NAME plateau SOURCES plateau_reader.cpp LIBRARIES cmd_plateau_impl)

if(CMDHUB_BUILD_TESTS)
  cmd_add_test(NAME plateau_test SOURCES test/plateau_test.cpp LIBRARIES cmd_plateau_impl LABELS plateau TIMEOUT 180)
  cmd_test_depends(plateau_test cmd_reader_plateau cmdconvert cmd_writer_cmd cmd_writer_particles)
  # libFuzzer target, built with clang by fuzz/run.sh (bounded run, label fuzz).
  find_program(CMDHUB_CLANGXX NAMES clang++-14 clang++)
  if(CMDHUB_CLANGXX)
    add_test(NAME plateau_fuzz COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run.sh 20 ${CMAKE_CURRENT_BINARY_DIR}/fuzz)
    set_tests_properties(plateau_fuzz PROPERTIES LABELS "fuzz;long" TIMEOUT 300 ENVIRONMENT "CXX_FUZZ=${CMDHUB_CLANGXX}")
  endif()
endif()

if(CMDHUB_BUILD_BENCH)
  add_executable(plateau_bench bench/plateau_bench.cpp)
  target_link_libraries(plateau_bench PRIVATE cmd_plateau_impl)
  target_compile_definitions(plateau_bench PRIVATE CMDHUB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
