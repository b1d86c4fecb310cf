# dmgen: synthetic DM sheets with ground truth (issue 3). A Python 3 script
# (standard library only); copied to <build>/bin/dmgen and installed as dmgen.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/dmgen.py ${CMAKE_BINARY_DIR}/bin/dmgen COPYONLY)
install(PROGRAMS dmgen.py DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME dmgen)
