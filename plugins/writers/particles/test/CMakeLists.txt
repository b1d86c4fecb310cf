# Tests of the particles writer (issue 5). test_particles_writer loads the
# plugin through the registry like cmdconvert; test_particle_city_model
# calls the model builder directly.
cmd_add_test(NAME particles_model_test SOURCES test_particle_city_model.cpp LIBRARIES cmd_particles_model)
cmd_add_test(NAME particles_writer_test SOURCES test_particles_writer.cpp)
add_dependencies(particles_writer_test cmd_writer_particles)
target_include_directories(particles_writer_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
