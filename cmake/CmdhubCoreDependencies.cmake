# What the core's implementation uses privately (the build tree only).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)    # sparse solvers of the gridders
find_package(PkgConfig REQUIRED)
pkg_check_modules(PROJ REQUIRED IMPORTED_TARGET proj)   # CRS names, ESRI WKT, reprojection
pkg_check_modules(LIBXML2 REQUIRED IMPORTED_TARGET libxml-2.0)  # cmd::XmlStream (the GML readers)
find_package(fmt 9 REQUIRED)                    # number formatting (cmdhub/text.hpp)
find_package(MPI REQUIRED COMPONENTS C CXX)     # cmdsolve, the solver, parallel HDF5
