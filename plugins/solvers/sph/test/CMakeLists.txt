cmd_add_test(NAME sph_kernel_test SOURCES test_kernel.cpp LIBRARIES cmd_sph_engine)
cmd_add_test(NAME sph_channel_test SOURCES test_channel.cpp LIBRARIES cmd_sph_engine)
cmd_add_test(NAME sph_channel_long_test SOURCES test_channel_long.cpp LIBRARIES cmd_sph_engine
             LABELS long TIMEOUT 3000)
cmd_add_test(NAME sph_hydrostatic_test SOURCES test_hydrostatic.cpp LIBRARIES cmd_sph_engine)
cmd_add_test(NAME sph_run_test SOURCES test_run.cpp LIBRARIES cmd_sph_engine)
