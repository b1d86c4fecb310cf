cmd_add_plugin(KIND writer NAME cmd SOURCES cmd_writer.cpp)
