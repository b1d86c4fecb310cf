cmd_add_test(NAME sph_kernel_test SOURCES test_kernel.cpp LIBRARIES cmd_sph_engine cmd_sph_validation)
cmd_add_test(NAME sph_boundary_test SOURCES test_boundary.cpp LIBRARIES cmd_sph_engine cmd_sph_validation)
cmd_add_test(NAME sph_channel_test SOURCES test_channel.cpp LIBRARIES cmd_sph_engine cmd_sph_validation)
cmd_add_test(NAME sph_channel_long_test SOURCES test_channel_long.cpp LIBRARIES cmd_sph_engine cmd_sph_validation
             LABELS long TIMEOUT 3000)
# Long variants are the same sources built with SPH_LONG (ctest labels are per executable).
cmd_add_test(NAME sph_hydrostatic_test SOURCES test_hydrostatic.cpp LIBRARIES cmd_sph_engine cmd_sph_validation)
cmd_add_test(NAME sph_hydrostatic_long_test SOURCES test_hydrostatic.cpp LIBRARIES cmd_sph_engine cmd_sph_validation
             LABELS long TIMEOUT 3000)
target_compile_definitions(sph_hydrostatic_long_test PRIVATE SPH_LONG=1)
cmd_add_test(NAME sph_run_test SOURCES test_run.cpp LIBRARIES cmd_sph_engine cmd_sph_validation)
# Distributed runs against the one-process run, at 1-4 ranks (issue 7).
cmd_add_test(NAME sph_parallel_test SOURCES test_parallel.cpp LIBRARIES cmd_sph_engine cmd_sph_validation MPI_RANKS 1 2 3 4
             TIMEOUT 900)
cmd_add_test(NAME sph_dambreak_test SOURCES test_dambreak.cpp LIBRARIES cmd_sph_engine cmd_sph_validation)
cmd_add_test(NAME sph_dambreak_long_test SOURCES test_dambreak.cpp LIBRARIES cmd_sph_engine cmd_sph_validation
             LABELS long TIMEOUT 3000)
target_compile_definitions(sph_dambreak_long_test PRIVATE SPH_LONG=1)
cmd_add_test(NAME sph_hazard_test SOURCES test_hazard.cpp LIBRARIES cmd_sph_engine cmd_sph_validation)
cmd_add_test(NAME sph_hazard_long_test SOURCES test_hazard.cpp LIBRARIES cmd_sph_engine cmd_sph_validation
             LABELS long TIMEOUT 3000)
target_compile_definitions(sph_hazard_long_test PRIVATE SPH_LONG=1)
# Wall pressure of a dam break against Lobovsky et al. 2014 (SPEC 12).
cmd_add_test(NAME sph_wall_pressure_test SOURCES test_wall_pressure.cpp LIBRARIES cmd_sph_engine cmd_sph_validation)
cmd_add_test(NAME sph_wall_pressure_long_test SOURCES test_wall_pressure.cpp LIBRARIES cmd_sph_engine cmd_sph_validation
             LABELS long TIMEOUT 3000)
target_compile_definitions(sph_wall_pressure_long_test PRIVATE SPH_LONG=1)
# Water at rest in a walled basin made by the particles writer (issue 16
# item 2): to 6 s in the default label, to 20 s in the long one.
cmd_add_test(NAME sph_basin_model_test SOURCES test_basin_model.cpp LIBRARIES cmd_sph_engine cmd_sph_validation)
cmd_add_test(NAME sph_basin_model_long_test SOURCES test_basin_model.cpp LIBRARIES cmd_sph_engine cmd_sph_validation
             LABELS long TIMEOUT 3000)
target_compile_definitions(sph_basin_model_long_test PRIVATE SPH_LONG=1)
cmd_test_depends(sph_basin_model_test cmd_writer_particles)
cmd_test_depends(sph_basin_model_long_test cmd_writer_particles)
