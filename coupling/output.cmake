# Tumbler - result output: the run's HDF5 result file and VTK XML frames.
#
# include()d by coupling/CMakeLists.txt (and by stand-alone test projects);
# every path is relative to this file. Defines the static library
# `tumbler_output`.
#
# Dependencies (all PUBLIC, so code and tests linking tumbler_output can use
# the HDF5 C API and VTK readers directly):
#   - HDF5, the OpenMPI build (pkg-config module hdf5-openmpi). Never the
#     serial build: the process also links OpenMPI, and two HDF5 libraries in
#     one process clash.
#   - MPI (parallel HDF5's headers include mpi.h): MPI::MPI_C when the
#     project has enabled the C language, otherwise (the Tumbler project is
#     CXX-only, and FindMPI's C component needs a C compiler) MPI::MPI_CXX
#     with the MPI-2 C++ bindings skipped, which is the same libmpi.
#   - VTK 9.1: CommonCore, CommonDataModel, IOXML only. None of these modules
#     implements a factory override, so vtk_module_autoinit is not needed; it
#     is called anyway (a no-op for these modules) so that adding a module
#     with overrides later keeps working.
# The imported targets are made GLOBAL so that targets in other directories
# (tests/coupling) can link tumbler_output.
include_guard(GLOBAL)

find_package(PkgConfig REQUIRED)
pkg_check_modules(TUMBLER_HDF5 REQUIRED IMPORTED_TARGET GLOBAL hdf5-openmpi)
get_property(_tumbler_output_languages GLOBAL PROPERTY ENABLED_LANGUAGES)
if("C" IN_LIST _tumbler_output_languages)
  find_package(MPI REQUIRED COMPONENTS C GLOBAL)
  set(_tumbler_output_mpi MPI::MPI_C)
else()
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI REQUIRED COMPONENTS CXX GLOBAL)
  set(_tumbler_output_mpi MPI::MPI_CXX)
endif()
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML GLOBAL)

add_library(tumbler_output STATIC
  ${CMAKE_CURRENT_LIST_DIR}/src/result_file.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/vtk_output.cc)
target_include_directories(tumbler_output PUBLIC ${CMAKE_CURRENT_LIST_DIR}/include)
target_compile_features(tumbler_output PUBLIC cxx_std_17)
set_target_properties(tumbler_output PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(tumbler_output PUBLIC
  PkgConfig::TUMBLER_HDF5
  ${_tumbler_output_mpi}
  VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
vtk_module_autoinit(TARGETS tumbler_output
  MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
