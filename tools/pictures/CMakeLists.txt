# tools/pictures: make-pictures (Python; nothing to build). Its test makes a
# synthetic run folder and checks the pictures, depths and iso-surfaces; with
# cmdsolve and the sph plugin built it also runs the solver for 30 steps on the
# synthetic model and makes pictures of that real output folder.
if(CMDHUB_BUILD_TESTS)
  add_test(NAME pictures COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_pictures.sh ${CMAKE_CURRENT_BINARY_DIR}/work)
  set(_env "OMPI_ALLOW_RUN_AS_ROOT=1" "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  if(TARGET cmdsolve)  # the sph plugin is configured after tools/; the test skips if it is not built
    list(APPEND _env "CMDSOLVE=$<TARGET_FILE:cmdsolve>" "CMDHUB_PLUGIN_PATH=${CMDHUB_PLUGIN_BUILD_DIR}")
  endif()
  set_tests_properties(pictures PROPERTIES TIMEOUT 600 ENVIRONMENT "${_env}")
endif()
