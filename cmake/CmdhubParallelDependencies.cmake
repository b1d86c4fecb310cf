# What cmdhub::parallel_io passes on (the HDF5 layer cmdhub/h5.hpp and the
# collective particle writer cmdhub/parallel_io.hpp): MPI's and parallel
# HDF5's C interfaces. Debian's parallel HDF5 header includes <mpi.h>.
find_package(MPI REQUIRED COMPONENTS C)
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "cmdhub needs parallel HDF5 (Debian: libhdf5-openmpi-dev); found a serial one at ${HDF5_INCLUDE_DIRS}")
endif()
