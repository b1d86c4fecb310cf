# The core: Common Modeling Data, its files, the plugin API and registry, and
# the algorithms any reader or writer may use. Never names a concrete plugin.
file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cmdhub_core SHARED ${CORE_SOURCES})
add_library(cmdhub::core ALIAS cmdhub_core)
set_target_properties(cmdhub_core PROPERTIES OUTPUT_NAME cmdhub EXPORT_NAME core
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(cmdhub_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(cmdhub_core PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(cmdhub_core PUBLIC Boost::boost Boost::filesystem ${HDF5_C_LIBRARIES}
                      nlohmann_json::nlohmann_json Eigen3::Eigen MPI::MPI_C ${CMAKE_DL_LIBS} Threads::Threads
                      PRIVATE PkgConfig::PROJ PkgConfig::LIBXML2)
target_compile_definitions(cmdhub_core PUBLIC ${HDF5_C_DEFINITIONS}
                           PRIVATE CMDHUB_VERSION="${PROJECT_VERSION}")
target_compile_options(cmdhub_core PRIVATE -Wall -Wextra)
install(TARGETS cmdhub_core EXPORT cmdhubTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/cmdhub DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(CMDHUB_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(CMDHUB_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/CMakeLists.txt)
  add_subdirectory(test)
endif()
