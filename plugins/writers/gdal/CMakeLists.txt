# The gdal writer (issue 18): GeoTIFF and GeoPackage. It shares
# cmd_gdal_support with the gdal reader (plugins/readers/gdal, configured first).
find_package(GDAL 3 REQUIRED)  # Debian: libgdal-dev
if(NOT TARGET cmd_gdal_support)
  add_library(cmd_gdal_support STATIC ${PROJECT_SOURCE_DIR}/plugins/readers/gdal/gdal_support.cpp)
  target_link_libraries(cmd_gdal_support PUBLIC GDAL::GDAL)
  target_include_directories(cmd_gdal_support PUBLIC ${PROJECT_SOURCE_DIR}/plugins/readers/gdal)
  set_target_properties(cmd_gdal_support PROPERTIES CXX_VISIBILITY_PRESET hidden POSITION_INDEPENDENT_CODE ON)
endif()
cmd_add_plugin(KIND writer NAME gdal SOURCES gdal_writer.cpp LIBRARIES cmd_gdal_support)

if(CMDHUB_BUILD_TESTS)
  cmd_add_test(NAME gdal_writer_test SOURCES test/gdal_writer_test.cpp LABELS gdal TIMEOUT 180)
  cmd_test_depends(gdal_writer_test cmd_writer_gdal cmd_reader_gdal cmd_reader_cmd cmd_reader_fgd cmdconvert)
endif()
