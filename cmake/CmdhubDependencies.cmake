# Dependencies, all from Debian (tools/setup installs them). Shared by the
# build and by the installed SDK (cmdhubConfig.cmake includes this file).
# What a plugin that links cmdhub::core needs: Boost (Boost.DLL's headers),
# nlohmann_json (report.hpp), threads. The core's own implementation needs
# more (CmdhubCoreDependencies.cmake) but does not pass it on, so that a
# plugin builds without MPI, HDF5 or Eigen headers.
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem program_options)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
