add_executable(cmdsolve main.cpp)
target_link_libraries(cmdsolve PRIVATE cmdhub_core cmdhub_parallel_io Boost::program_options MPI::MPI_CXX)
target_compile_definitions(cmdsolve PRIVATE CMDHUB_VERSION="${PROJECT_VERSION}")
install(TARGETS cmdsolve RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(CMDHUB_BUILD_TESTS)
  # The probe solver, in a folder of its own (found only through --plugin-path).
  add_library(cmd_solver_probe MODULE test/probe_solver.cpp)
  target_link_libraries(cmd_solver_probe PRIVATE cmdhub_core MPI::MPI_C)
  target_compile_definitions(cmd_solver_probe PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  set_target_properties(cmd_solver_probe PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test-plugins/probe)
  add_dependencies(cmdsolve cmd_solver_probe)
  set(_env "OMPI_ALLOW_RUN_AS_ROOT=1" "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1" "OMPI_MCA_rmaps_base_oversubscribe=1"
           "MPIEXEC=${MPIEXEC_EXECUTABLE}" "CMDSOLVE=$<TARGET_FILE:cmdsolve>"
           "PROBE_DIR=${CMAKE_BINARY_DIR}/test-plugins/probe")
  # Exit codes, --report, old spellings; at 2 ranks also the errors only one
  # rank sees, each under a timeout (issue 15).
  foreach(np 1 2)
    add_test(NAME cmdsolve_cli_np_${np}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/cmdsolve_test.sh ${CMAKE_CURRENT_BINARY_DIR}/test-np${np} ${np})
    set_tests_properties(cmdsolve_cli_np_${np} PROPERTIES ENVIRONMENT "${_env}" TIMEOUT 600 PROCESSORS ${np})
  endforeach()
endif()
