# tools/pictures: make-pictures (Python; nothing to build). Its test makes a
# synthetic run folder and checks the pictures, depths and iso-surfaces.
if(CMDHUB_BUILD_TESTS)
  add_test(NAME pictures COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_pictures.sh ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties(pictures PROPERTIES TIMEOUT 600)
endif()
