# shelf-bathymetry: a synthetic plane shelf under a CMD file's sea cells (the demo's sea bed).
add_executable(shelf-bathymetry main.cpp)
target_link_libraries(shelf-bathymetry PRIVATE cmdhub_core)
