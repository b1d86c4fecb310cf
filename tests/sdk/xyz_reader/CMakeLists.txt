# A third-party plugin: one source file and three lines of CMake.
cmake_minimum_required(VERSION 3.25)
project(xyz_reader CXX)
find_package(cmdhub REQUIRED)
cmd_add_plugin(KIND reader NAME xyz SOURCES xyz_reader.cpp)
