cmd_add_plugin(KIND reader NAME cmd SOURCES cmd_reader.cpp)
