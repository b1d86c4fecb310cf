# Tests of the particles writer (issue 5). test_particles_writer loads the
# plugin through the registry like cmdconvert; test_particle_city_model
# calls the model builder directly.
cmd_add_test(NAME particles_model_test SOURCES test_particle_city_model.cpp LIBRARIES cmd_particles_model)
cmd_add_test(NAME particles_writer_test SOURCES test_particles_writer.cpp)
add_dependencies(particles_writer_test cmd_writer_particles)
target_include_directories(particles_writer_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
cmd_add_test(NAME particles_bcc_test SOURCES test_particles_bcc.cpp)
add_dependencies(particles_bcc_test cmd_writer_particles)
target_include_directories(particles_bcc_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# cmdconvert --from cmd --to particles (needs the cmd reader: a build with
# CMDHUB_PLUGINS set must list cmd too).
if(TARGET cmdconvert AND TARGET cmd_reader_cmd)
  cmd_add_test(NAME particles_cli_test SOURCES test_particles_cli.cpp)
  add_dependencies(particles_cli_test cmdconvert cmd_reader_cmd cmd_writer_particles)
  target_include_directories(particles_cli_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()

# ParaView opens the file (issue 5): a model with a count known by hand is
# written, then pvpython reads its XDMF sidecar with each of ParaView's XDMF
# readers (Xdmf3ReaderS, Xdmf3ReaderT, the legacy XDMFReader) and checks the
# points, one vertex cell per point (else nothing is drawn), the arrays and
# the kind counts (pv_point_count.py). No rendering, so no display is needed. tools/setup installs ParaView (Debian
# paraview + python3-paraview); the test is not skipped when pvpython is
# missing: it fails and says so, because CI must run it.
add_executable(pv_sample_model pv_sample_model.cpp)
target_link_libraries(pv_sample_model PRIVATE cmdhub_core)
add_dependencies(pv_sample_model cmd_writer_particles)
find_program(PVPYTHON_EXECUTABLE pvpython)
set(_pv_file ${CMAKE_CURRENT_BINARY_DIR}/pv_sample.h5)
add_test(NAME particles_pv_sample_model COMMAND pv_sample_model ${_pv_file})
set_tests_properties(particles_pv_sample_model PROPERTIES FIXTURES_SETUP particles_pv_sample
                     ENVIRONMENT "CMDHUB_PLUGIN_PATH=${CMDHUB_PLUGIN_BUILD_DIR}")
if(PVPYTHON_EXECUTABLE)
  # 30 x 20 columns x 2 layers = 1200 boundary, 10 x 20 x 5 = 1000 fluid.
  add_test(NAME particles_pvpython_point_count
           COMMAND ${PVPYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/pv_point_count.py ${_pv_file}.xmf 2200 1200 1000
                   --normals)
else()
  message(WARNING "pvpython not found: particles_pvpython_point_count will fail; install ParaView (tools/setup --deps)")
  add_test(NAME particles_pvpython_point_count
           COMMAND sh -c "echo 'pvpython not found: install Debian paraview python3-paraview (tools/setup --deps)'; exit 1")
endif()
set_tests_properties(particles_pvpython_point_count PROPERTIES FIXTURES_REQUIRED particles_pv_sample TIMEOUT 120)

# cmdconvert --from dmd --to particles on a dmgen sheet (needs the dmd reader
# and the cmd writer, and python3 for dmgen).
if(TARGET cmdconvert AND TARGET cmd_reader_dmd AND TARGET cmd_writer_cmd)
  cmd_add_test(NAME particles_dm_e2e_test SOURCES test_particles_dm_e2e.cpp)
  add_dependencies(particles_dm_e2e_test cmdconvert cmd_reader_dmd cmd_writer_cmd cmd_writer_particles)
  target_include_directories(particles_dm_e2e_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()

# The README's worked example (a laboratory tank from a hand-written CMD
# file): doc/tank_cmd.py, cmdconvert and 5 steps of cmdsolve, checking the
# lines the README shows.
if(TARGET cmdconvert AND TARGET cmdsolve AND TARGET cmd_reader_cmd AND TARGET cmd_solver_sph)
  add_test(NAME particles_tank_example
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tank_example.sh ${CMAKE_CURRENT_BINARY_DIR}/tank_example)
  set_tests_properties(particles_tank_example PROPERTIES TIMEOUT 300
                       ENVIRONMENT "CMDHUB_PLUGIN_PATH=${CMDHUB_PLUGIN_BUILD_DIR};OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;MPIEXEC=${MPIEXEC_EXECUTABLE};CMDSOLVE=$<TARGET_FILE:cmdsolve>;CMDCONVERT=$<TARGET_FILE:cmdconvert>")
endif()
