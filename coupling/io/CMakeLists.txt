# Result output: the run's HDF5 result file and the writing of run results; where VTK and
# deal.II are built, the run's VTK XML frames.
#   - HDF5: the OpenMPI build (pkg-config module hdf5-openmpi) where deal.II is, never the serial
#     one there: the process also links OpenMPI, and two HDF5 libraries in one process clash. The
#     lean build (no MPI) takes the serial HDF5 CMake finds. The file is written by one process
#     with the default driver either way (result_file.h).
#   - MPI (parallel HDF5's headers include mpi.h): MPI::MPI_C (the project enables C for it).
#   - VTK 9.1: CommonCore, CommonDataModel, IOXML only (VTK's IOHDF would link serial HDF5).
#     None of these implements a factory override; vtk_module_autoinit is called anyway so that
#     adding a module with overrides keeps working.
add_library(tumbler_io STATIC
  src/checkpoint_file.cc
  src/hdf5_support.cc
  src/result_file.cc
  src/result_reader.cc
  src/run_results.cc
  src/series_stream.cc)
target_include_directories(tumbler_io PUBLIC include)
# A checkpoint names the version that wrote it.
target_compile_definitions(tumbler_io PRIVATE TUMBLER_VERSION="${PROJECT_VERSION}")
target_link_libraries(tumbler_io PUBLIC tumbler_analysis tumbler_exchange fmt::fmt)
if(TUMBLER_LEAN)
  find_package(HDF5 REQUIRED COMPONENTS C)  # found already (coupling/CMakeLists.txt)
  target_sources(tumbler_io PRIVATE src/frames_unavailable.cc)
  target_link_libraries(tumbler_io PUBLIC HDF5::HDF5)
else()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(TUMBLER_HDF5 REQUIRED IMPORTED_TARGET GLOBAL hdf5-openmpi)
  find_package(MPI REQUIRED COMPONENTS C)
  find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
  target_sources(tumbler_io PRIVATE src/run_frames.cc src/vtk_output.cc)
  target_link_libraries(tumbler_io PUBLIC PkgConfig::TUMBLER_HDF5 MPI::MPI_C
                        VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
  vtk_module_autoinit(TARGETS tumbler_io MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
endif()
