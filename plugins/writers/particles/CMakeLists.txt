# The particle city model writer (issue 5, SPEC 9, paper 2.(1)b).
# The model builder is a static library so that the unit tests and the
# benchmark call BoundaryParticleSampler and friends directly; the plugin
# links it with hidden visibility, so only the CMD_PLUGIN aliases are seen.
add_library(cmd_particles_model STATIC particle_city_model.cpp transect.cpp)
target_link_libraries(cmd_particles_model PUBLIC cmdhub::core)
target_include_directories(cmd_particles_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(cmd_particles_model PROPERTIES POSITION_INDEPENDENT_CODE ON
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(cmd_particles_model PRIVATE -Wall -Wextra)

cmd_add_plugin(KIND writer NAME particles SOURCES particles_writer.cpp LIBRARIES cmd_particles_model)
target_compile_options(cmd_writer_particles PRIVATE -Wall -Wextra)

if(CMDHUB_BUILD_TESTS)
  add_subdirectory(test)
endif()
if(CMDHUB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
