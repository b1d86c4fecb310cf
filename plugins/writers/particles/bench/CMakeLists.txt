# Speed and memory of the particles writer on a paper-sized city (issue 5).
# Run: build/bin/bench_particles_writer (not a test: timings are measured, not asserted).
add_executable(bench_particles_writer bench_particles_writer.cpp)
target_link_libraries(bench_particles_writer PRIVATE cmdhub::core)
add_dependencies(bench_particles_writer cmd_writer_particles)
