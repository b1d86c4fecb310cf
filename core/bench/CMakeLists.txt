# Terrain benchmarks (issue 4). Needs add_subdirectory(core/bench) from the top
# level (or core/CMakeLists.txt) when CMDHUB_BUILD_BENCH is on.
# Google Benchmark comes with `tools/setup bench`; without it only terrain_bench is left out.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(terrain_bench terrain_bench.cpp)
  target_link_libraries(terrain_bench PRIVATE cmdhub_core benchmark::benchmark benchmark::benchmark_main)
else()
  message(STATUS "Google Benchmark not found (tools/setup bench installs it): terrain_bench is not built")
endif()
# Prints the accuracy / timing table; terrain_vs_gmt.sh runs it beside GMT's surface.
add_executable(terrain_figures terrain_figures.cpp)
target_link_libraries(terrain_figures PRIVATE cmdhub_core)
# Grids a CMD file's samples with the default gridder, per-level seconds and
# iterations; terrain_real_vs_gmt.sh runs it on the real excerpt beside GMT.
add_executable(terrain_real terrain_real.cpp)
target_link_libraries(terrain_real PRIVATE cmdhub_core)
