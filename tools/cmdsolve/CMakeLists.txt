add_executable(cmdsolve main.cpp)
target_link_libraries(cmdsolve PRIVATE cmdhub_core Boost::program_options MPI::MPI_CXX)
target_compile_definitions(cmdsolve PRIVATE CMDHUB_VERSION="${PROJECT_VERSION}")
install(TARGETS cmdsolve RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
