# Models and comparisons of the SPH validation cases, and the end-to-end
# ctests that run them through `mpirun -np 1 cmdsolve`.
add_executable(sph-validation-model sph_validation_model.cpp)
target_link_libraries(sph-validation-model PRIVATE cmd_sph_validation)
# The tsunami cases (issue 17), run in-process: figures for the README.
add_executable(sph-tsunami-validation sph_tsunami_validation.cpp)
target_link_libraries(sph-tsunami-validation PRIVATE cmd_sph_tsunami_cases)

if(CMDHUB_BUILD_TESTS)
  set(_env "CMDHUB_PLUGIN_PATH=${CMDHUB_PLUGIN_BUILD_DIR}"
           "OMPI_ALLOW_RUN_AS_ROOT=1" "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
           "OMPI_MCA_rmaps_base_oversubscribe=1"
           "MPIEXEC=${MPIEXEC_EXECUTABLE}" "CMDSOLVE=$<TARGET_FILE:cmdsolve>"
           "SPH_MODEL=$<TARGET_FILE:sph-validation-model>")
  # Poiseuille to t = 20 s through cmdsolve under mpirun -np 1: the error at
  # t = 10 and 20 s must stay under 1 % of the steady speed.
  add_test(NAME sph_cmdsolve_poiseuille_np_1
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cmdsolve.sh poiseuille ${CMAKE_CURRENT_BINARY_DIR}/e2e)
  # cmdsolve's errors: unknown case key, bad value, missing model, faults.
  add_test(NAME sph_cmdsolve_errors
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cmdsolve.sh errors ${CMAKE_CURRENT_BINARY_DIR}/e2e-errors)
  # The same under mpirun -np 2 (issue 7): the decomposition cuts the periodic
  # channel; errors still give one line (rank 0's), exit 1.
  add_test(NAME sph_cmdsolve_poiseuille_np_2
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cmdsolve.sh poiseuille ${CMAKE_CURRENT_BINARY_DIR}/e2e-np2 2)
  add_test(NAME sph_cmdsolve_errors_np_2
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cmdsolve.sh errors ${CMAKE_CURRENT_BINARY_DIR}/e2e-errors-np2 2)
  # Case files with the keys' old snake_case spellings still run, one warning line per old key (issue 15).
  add_test(NAME sph_cmdsolve_old_spelling
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cmdsolve.sh old_spelling ${CMAKE_CURRENT_BINARY_DIR}/e2e-old-spelling)
  set_tests_properties(sph_cmdsolve_poiseuille_np_1 sph_cmdsolve_errors sph_cmdsolve_poiseuille_np_2
                       sph_cmdsolve_errors_np_2 sph_cmdsolve_old_spelling PROPERTIES ENVIRONMENT "${_env}" TIMEOUT 600)
  # The sph README's case-key table is `cmdsolve --help-plugin sph` (case_keys_table.py).
  add_test(NAME sph_readme_case_keys
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/case_keys_table.py $<TARGET_FILE:cmdsolve>
                   --check ${PROJECT_SOURCE_DIR}/plugins/solvers/sph/README.md)
  set_tests_properties(sph_readme_case_keys PROPERTIES ENVIRONMENT "${_env}" TIMEOUT 60)
  # ParaView opens a run's time series (snapshots.xmf): each of its XDMF
  # readers (Xdmf3ReaderS, Xdmf3ReaderT, the legacy XDMFReader) must see 3
  # steps of 234 points in 234 vertex cells with the solver's arrays
  # (plugins/writers/particles/test/pv_point_count.py). The run is made on 2
  # ranks, so the snapshots come from the collective writer.
  add_test(NAME sph_series_run_np_2
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cmdsolve.sh series ${CMAKE_CURRENT_BINARY_DIR}/series 2)
  set_tests_properties(sph_series_run_np_2 PROPERTIES FIXTURES_SETUP sph_series ENVIRONMENT "${_env}" TIMEOUT 120
                       PROCESSORS 2)
  find_program(PVPYTHON_EXECUTABLE pvpython)
  if(PVPYTHON_EXECUTABLE)
    add_test(NAME sph_pvpython_series
             COMMAND ${PVPYTHON_EXECUTABLE} ${CMAKE_SOURCE_DIR}/plugins/writers/particles/test/pv_point_count.py
                     ${CMAKE_CURRENT_BINARY_DIR}/series/run/snapshots.xmf 234 54 180 --steps 3 --solver-fields)
  else()
    add_test(NAME sph_pvpython_series
             COMMAND sh -c "echo 'pvpython not found: install Debian paraview python3-paraview (tools/setup --deps pictures)'; exit 1")
  endif()
  set_tests_properties(sph_pvpython_series PROPERTIES FIXTURES_REQUIRED sph_series TIMEOUT 120)
  set_tests_properties(sph_cmdsolve_poiseuille_np_1 PROPERTIES PROCESSORS 1)
  set_tests_properties(sph_cmdsolve_poiseuille_np_2 sph_cmdsolve_errors_np_2 PROPERTIES PROCESSORS 2)
endif()
