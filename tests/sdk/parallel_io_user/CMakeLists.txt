# A third-party program that writes particle files collectively: it asks for
# the parallel_io component, which brings MPI and parallel HDF5.
cmake_minimum_required(VERSION 3.25)
project(parallel_io_user CXX)
find_package(cmdhub REQUIRED COMPONENTS parallel_io)
add_executable(parallel_io_user main.cpp)
target_link_libraries(parallel_io_user PRIVATE cmdhub::parallel_io)
