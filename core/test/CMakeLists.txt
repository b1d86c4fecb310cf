# Every core/test/*_test.cpp is part of one GoogleTest executable.
file(GLOB CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(CORE_TEST_SOURCES)
  cmd_add_test(NAME core_tests SOURCES ${CORE_TEST_SOURCES})
endif()
