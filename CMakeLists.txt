cmake_minimum_required(VERSION 3.25)
project(cmdhub VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "GIS data to particle city models and parallel SPH tsunami runs")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CmdhubDependencies)
include(CmdhubParallelDependencies)
include(CmdhubCoreDependencies)

# Build tree mirrors the install tree, so that the registry's default plugin
# directory (<exe>/../lib/cmdhub/plugins) works in both.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMDHUB_PLUGIN_SUBDIR ${CMAKE_INSTALL_LIBDIR}/cmdhub/plugins)
set(CMDHUB_PLUGIN_BUILD_DIR ${CMAKE_BINARY_DIR}/lib/cmdhub/plugins)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)

option(CMDHUB_BUILD_TESTS "Build the tests" ON)
option(CMDHUB_BUILD_BENCH "Build the benchmarks" ON)
set(CMDHUB_PLUGINS "" CACHE STRING "Plugins to build, by folder name (empty: all); for quick developer builds")
if(CMDHUB_BUILD_TESTS)
  enable_testing()
  find_package(GTest)
  if(NOT GTest_FOUND)
    message(FATAL_ERROR "GoogleTest not found: `tools/setup test` installs it (Debian libgtest-dev), "
                        "or configure with -DCMDHUB_BUILD_TESTS=OFF")
  endif()
  include(GoogleTest)
endif()

include(CmdhubPlugin)

add_subdirectory(core)
add_subdirectory(tools)

# Every plugin folder with a CMakeLists.txt is built: adding a format is one
# folder, the core never names a plugin.
file(GLOB _plugin_dirs LIST_DIRECTORIES true
     ${CMAKE_CURRENT_SOURCE_DIR}/plugins/readers/*
     ${CMAKE_CURRENT_SOURCE_DIR}/plugins/writers/*
     ${CMAKE_CURRENT_SOURCE_DIR}/plugins/solvers/*)
list(SORT _plugin_dirs)
foreach(dir IN LISTS _plugin_dirs)
  get_filename_component(_name ${dir} NAME)
  if(EXISTS ${dir}/CMakeLists.txt AND (NOT CMDHUB_PLUGINS OR _name IN_LIST CMDHUB_PLUGINS))
    add_subdirectory(${dir})
  endif()
endforeach()

if(CMDHUB_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(CMDHUB_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# The SDK: find_package(cmdhub) gives cmdhub::core and cmd_add_plugin();
# find_package(cmdhub COMPONENTS parallel_io) also cmdhub::parallel_io.
include(CMakePackageConfigHelpers)
install(EXPORT cmdhubTargets NAMESPACE cmdhub:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cmdhub)
install(EXPORT cmdhubParallelIoTargets NAMESPACE cmdhub:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cmdhub)
configure_package_config_file(cmake/cmdhubConfig.cmake.in
  ${CMAKE_BINARY_DIR}/cmdhubConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cmdhub)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cmdhubConfigVersion.cmake COMPATIBILITY ExactVersion)
install(FILES ${CMAKE_BINARY_DIR}/cmdhubConfig.cmake ${CMAKE_BINARY_DIR}/cmdhubConfigVersion.cmake
              cmake/CmdhubPlugin.cmake cmake/CmdhubDependencies.cmake cmake/CmdhubParallelDependencies.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cmdhub)
