# cmd_add_plugin(KIND reader|writer|solver NAME name SOURCES a.cpp ... [LIBRARIES ...])
# builds libcmd_<kind>_<name>.so into the plugin directory, with hidden
# visibility so that only the exported aliases are seen. Works in the cmdhub
# tree and, through find_package(cmdhub), out of it.
function(cmd_add_plugin)
  cmake_parse_arguments(P "" "KIND;NAME" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT P_KIND MATCHES "^(reader|writer|solver)$")
    message(FATAL_ERROR "cmd_add_plugin: KIND must be reader, writer or solver, not '${P_KIND}'")
  endif()
  set(target cmd_${P_KIND}_${P_NAME})
  add_library(${target} MODULE ${P_SOURCES})
  if(TARGET cmdhub::core)
    target_link_libraries(${target} PRIVATE cmdhub::core ${P_LIBRARIES})
  else()
    target_link_libraries(${target} PRIVATE cmdhub_core ${P_LIBRARIES})
  endif()
  target_compile_features(${target} PRIVATE cxx_std_20)
  set_target_properties(${target} PROPERTIES
    PREFIX "lib" OUTPUT_NAME ${target}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  if(DEFINED CMDHUB_PLUGIN_BUILD_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMDHUB_PLUGIN_BUILD_DIR})
    install(TARGETS ${target} LIBRARY DESTINATION ${CMDHUB_PLUGIN_SUBDIR})
  endif()
endfunction()

# cmd_add_test(NAME name SOURCES ... [LIBRARIES ...] [LABELS ...] [MPI_RANKS 1 2 4] [MPI_MAIN])
# A GoogleTest executable. With MPI_RANKS, one ctest per rank count,
# <name>_np_<n>, run under mpirun (oversubscribed, root allowed); the sources
# then give main(), or MPI_MAIN brings the shared one (cmd_mpi_test_main.cpp:
# MPI_Init, rank 0 prints, any rank's failure fails all).
# CMDHUB_PLUGIN_PATH points at the plugins just built (PDAL's test macro idea).
function(cmd_add_test)
  cmake_parse_arguments(T "MPI_MAIN" "NAME;TIMEOUT" "SOURCES;LIBRARIES;LABELS;MPI_RANKS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES} ${PROJECT_SOURCE_DIR}/cmake/cmd_test_env.cpp)
  target_link_libraries(${T_NAME} PRIVATE cmdhub_core GTest::gtest ${T_LIBRARIES})
  if(T_MPI_MAIN)
    target_sources(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR}/cmake/cmd_mpi_test_main.cpp)
    target_link_libraries(${T_NAME} PRIVATE MPI::MPI_C)
    target_compile_definitions(${T_NAME} PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  endif()
  if(NOT T_MPI_RANKS)
    target_link_libraries(${T_NAME} PRIVATE GTest::gtest_main)
  endif()
  target_compile_definitions(${T_NAME} PRIVATE CMDHUB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             CMDHUB_BINARY_DIR="${PROJECT_BINARY_DIR}"
                             CMDHUB_PLUGIN_BUILD_DIR="${CMDHUB_PLUGIN_BUILD_DIR}")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  set(env "CMDHUB_PLUGIN_PATH=${CMDHUB_PLUGIN_BUILD_DIR}"
          "CMDHUB_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
          "CMDHUB_BINARY_DIR=${PROJECT_BINARY_DIR}"
          "OMPI_ALLOW_RUN_AS_ROOT=1" "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
          "OMPI_MCA_rmaps_base_oversubscribe=1")
  if(T_MPI_RANKS)
    foreach(np IN LISTS T_MPI_RANKS)
      add_test(NAME ${T_NAME}_np_${np}
               COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} --oversubscribe
                       $<TARGET_FILE:${T_NAME}>)
      set_tests_properties(${T_NAME}_np_${np} PROPERTIES ENVIRONMENT "${env}" TIMEOUT ${T_TIMEOUT}
                           PROCESSORS ${np})
      if(T_LABELS)
        set_tests_properties(${T_NAME}_np_${np} PROPERTIES LABELS "${T_LABELS}")
      endif()
    endforeach()
  else()
    set(props TIMEOUT ${T_TIMEOUT})  # environment: cmd_test_env.cpp
    if(T_LABELS)
      list(APPEND props LABELS "${T_LABELS}")
    endif()
    gtest_discover_tests(${T_NAME} PROPERTIES ${props} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# cmd_test_depends(TEST TARGET ...): TEST is built after each TARGET that
# exists once the whole tree is configured (a reader's test may run a writer,
# configured later; a build with CMDHUB_PLUGINS may leave one out).
function(cmd_test_depends test)
  # EVAL: the arguments are substituted now, not when the deferred call runs.
  list(JOIN ARGN " " targets)
  cmake_language(EVAL CODE
    "cmake_language(DEFER DIRECTORY \"${PROJECT_SOURCE_DIR}\" CALL _cmd_test_depends_now ${test} ${targets})")
endfunction()
function(_cmd_test_depends_now test)
  foreach(t IN LISTS ARGN)
    if(TARGET ${t})
      add_dependencies(${test} ${t})
    endif()
  endforeach()
endfunction()
