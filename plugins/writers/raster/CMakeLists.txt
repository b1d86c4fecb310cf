cmd_add_plugin(KIND writer NAME raster SOURCES raster_writer.cpp)
