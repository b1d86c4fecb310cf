# Physical checks of a tsunami run on a city (issue 9 part 4, SPEC 12): each
# case goes through the real chain, a CMD file written by physical-case ->
# cmdconvert --from cmd --to particles -> mpirun -np N cmdsolve --solver sph,
# and physical-case check reads every snapshot (one every 10 steps) and the
# run's report. README.md here says what each test checks, how long it takes
# and how it was shown that it can fail.
#
# One ctest per case and rank count, physical_<case>_np_<N>. The rank counts
# are CMDHUB_PHYSICAL_RANKS (default 1 and 2;
# -DCMDHUB_PHYSICAL_RANKS="1;2;4" adds 4-rank tests).
set(CMDHUB_PHYSICAL_RANKS "1;2" CACHE STRING "MPI rank counts of the physical-check tests (tests/physical)")

add_executable(physical-case physical_case.cpp)
target_link_libraries(physical-case PRIVATE cmdhub_core nlohmann_json::nlohmann_json fmt::fmt)

if(TARGET cmdsolve AND TARGET cmdconvert AND TARGET cmd_solver_sph AND TARGET cmd_writer_particles
   AND TARGET cmd_reader_cmd)
  set(_env "CMDHUB_PLUGIN_PATH=${CMDHUB_PLUGIN_BUILD_DIR}"
           "OMPI_ALLOW_RUN_AS_ROOT=1" "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
           "OMPI_MCA_rmaps_base_oversubscribe=1"
           "MPIEXEC=${MPIEXEC_EXECUTABLE}" "CMDSOLVE=$<TARGET_FILE:cmdsolve>"
           "CMDCONVERT=$<TARGET_FILE:cmdconvert>" "PHYSICAL_CASE=$<TARGET_FILE:physical-case>")
  foreach(np IN LISTS CMDHUB_PHYSICAL_RANKS)
    # (a) + (b) on a small city, and tampered copies of its run must fail (b).
    add_test(NAME physical_city_np_${np}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_case.sh city ${np} ${CMAKE_CURRENT_BINARY_DIR}/city_np_${np})
    # (a) + (b) + (c) on the two-building case; (c) with the roles swapped must fail.
    add_test(NAME physical_two_buildings_np_${np}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_case.sh two-buildings ${np}
                     ${CMAKE_CURRENT_BINARY_DIR}/two_buildings_np_${np})
    # Control: the tall building taken out of the model; (a) must fail, naming it.
    add_test(NAME physical_guard_no_tall_building_np_${np}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_case.sh no-tall-building ${np}
                     ${CMAKE_CURRENT_BINARY_DIR}/no_tall_building_np_${np} --sph.time.end 1.2)
    # (a) + (b) on a model cut through a building (periodic across the cut);
    # the same with the cut side open as the old writer left it must fail (a).
    add_test(NAME physical_cut_buildings_np_${np}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_case.sh cut-buildings ${np}
                     ${CMAKE_CURRENT_BINARY_DIR}/cut_buildings_np_${np})
    set_tests_properties(physical_city_np_${np} physical_two_buildings_np_${np}
                         physical_guard_no_tall_building_np_${np} physical_cut_buildings_np_${np}
                         PROPERTIES ENVIRONMENT "${_env}" TIMEOUT 600 PROCESSORS ${np} LABELS physical)
  endforeach()
endif()
