# The gdal reader (issue 18): any raster or vector GDAL opens. The code that
# the gdal writer shares (GDAL set-up, errors, spatial references) is the
# static library cmd_gdal_support.
find_package(GDAL 3 REQUIRED)  # Debian: libgdal-dev

add_library(cmd_gdal_support STATIC gdal_support.cpp)
target_link_libraries(cmd_gdal_support PUBLIC GDAL::GDAL)
target_include_directories(cmd_gdal_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(cmd_gdal_support PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                      POSITION_INDEPENDENT_CODE ON)
target_compile_options(cmd_gdal_support PRIVATE -Wall -Wextra)

add_library(cmd_gdal_read STATIC gdal_read.cpp)
target_link_libraries(cmd_gdal_read PUBLIC cmdhub_core cmd_gdal_support)
set_target_properties(cmd_gdal_read PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(cmd_gdal_read PRIVATE -Wall -Wextra)

cmd_add_plugin(KIND reader NAME gdal SOURCES gdal_reader.cpp LIBRARIES cmd_gdal_read)

if(CMDHUB_BUILD_TESTS)
  cmd_add_test(NAME gdal_reader_test SOURCES test/gdal_reader_test.cpp LIBRARIES cmd_gdal_read LABELS gdal TIMEOUT 180)
  cmd_test_depends(gdal_reader_test cmd_reader_gdal cmdconvert cmd_writer_cmd)
endif()
