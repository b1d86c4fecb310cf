cmd_add_plugin(KIND writer NAME geojson SOURCES geojson_writer.cpp)
