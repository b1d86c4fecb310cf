add_executable(cmdconvert main.cpp)
target_link_libraries(cmdconvert PRIVATE cmdhub_core Boost::program_options)
target_compile_definitions(cmdconvert PRIVATE CMDHUB_VERSION="${PROJECT_VERSION}")
install(TARGETS cmdconvert RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
