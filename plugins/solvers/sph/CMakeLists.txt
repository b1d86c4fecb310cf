# The SPH solver. The scheme is a static library so that the tests and the
# benchmark drive it directly; the plugin is a thin wrapper around it.
# Every source of src/ and src/parallel/ but the plugin's entry point.
file(GLOB _sph_engine_sources CONFIGURE_DEPENDS src/*.cpp src/parallel/*.cpp)
list(REMOVE_ITEM _sph_engine_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/sph_plugin.cpp)
add_library(cmd_sph_engine STATIC ${_sph_engine_sources})
target_include_directories(cmd_sph_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cmd_sph_engine PUBLIC cmdhub_core cmdhub::parallel_io MPI::MPI_C)
# The C API only (Open MPI's mpi.h would otherwise pull in its deprecated C++ bindings).
target_compile_definitions(cmd_sph_engine PUBLIC OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
target_compile_options(cmd_sph_engine PRIVATE -Wall -Wextra)
set_target_properties(cmd_sph_engine PROPERTIES POSITION_INDEPENDENT_CODE ON
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

cmd_add_plugin(KIND solver NAME sph SOURCES src/sph_plugin.cpp LIBRARIES cmd_sph_engine)

if(CMDHUB_BUILD_TESTS)
  add_subdirectory(test)
endif()
if(CMDHUB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
