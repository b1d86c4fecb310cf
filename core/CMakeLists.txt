# The core: Common Modeling Data, its files, the plugin API and registry, and
# the algorithms any reader or writer may use. Never names a concrete plugin.
#
# Two libraries, so that a plugin builds without MPI, HDF5 or Eigen headers:
#   cmdhub::core         libcmdhub.so: everything but collective I/O. Passes on
#                        only Boost, nlohmann_json and threads; HDF5, MPI,
#                        Eigen, PROJ and {fmt} are private to it.
#   cmdhub::parallel_io  libcmdhub_parallel_io.so: the collective particle
#                        writer (cmdhub/parallel_io.hpp, parallel HDF5 over an
#                        MPI communicator) and the HDF5 layer's usage
#                        requirements (cmdhub/h5.hpp). Passes on MPI and HDF5.

# HDF5 as the core uses it (parallel HDF5's header includes <mpi.h>).
add_library(cmdhub_hdf5 INTERFACE)
add_library(cmdhub::hdf5 ALIAS cmdhub_hdf5)
set_target_properties(cmdhub_hdf5 PROPERTIES EXPORT_NAME hdf5)
target_include_directories(cmdhub_hdf5 INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(cmdhub_hdf5 INTERFACE ${HDF5_C_LIBRARIES} MPI::MPI_C)
# The C API only (Open MPI's mpi.h would otherwise pull in its deprecated C++ bindings).
target_compile_definitions(cmdhub_hdf5 INTERFACE ${HDF5_C_DEFINITIONS} OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)

file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER CORE_SOURCES EXCLUDE REGEX "/src/parallel_io/")
add_library(cmdhub_core SHARED ${CORE_SOURCES})
add_library(cmdhub::core ALIAS cmdhub_core)
set_target_properties(cmdhub_core PROPERTIES OUTPUT_NAME cmdhub EXPORT_NAME core
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(cmdhub_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cmdhub_core
  PUBLIC Boost::boost Boost::filesystem nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS} Threads::Threads
  PRIVATE $<BUILD_INTERFACE:cmdhub_hdf5> Eigen3::Eigen PkgConfig::PROJ PkgConfig::LIBXML2 fmt::fmt Boost::program_options)
target_compile_definitions(cmdhub_core PRIVATE CMDHUB_VERSION="${PROJECT_VERSION}")
target_compile_options(cmdhub_core PRIVATE -Wall -Wextra)

file(GLOB PARALLEL_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/parallel_io/*.cpp)
add_library(cmdhub_parallel_io SHARED ${PARALLEL_IO_SOURCES})
add_library(cmdhub::parallel_io ALIAS cmdhub_parallel_io)
set_target_properties(cmdhub_parallel_io PROPERTIES OUTPUT_NAME cmdhub_parallel_io EXPORT_NAME parallel_io
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(cmdhub_parallel_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cmdhub_parallel_io PUBLIC cmdhub_core cmdhub_hdf5)
target_compile_options(cmdhub_parallel_io PRIVATE -Wall -Wextra)

install(TARGETS cmdhub_core EXPORT cmdhubTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS cmdhub_parallel_io cmdhub_hdf5 EXPORT cmdhubParallelIoTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/cmdhub DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(CMDHUB_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(CMDHUB_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/CMakeLists.txt)
  add_subdirectory(test)
endif()
