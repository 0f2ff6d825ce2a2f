# The charge library: DEM on CPU (OpenMP) and CUDA. Needs no deal.II, HDF5 or VTK.
# The execution policies (OpenMP and CUDA: buffers, for_each, sums, scans, sorts), header-only:
# they know nothing of particles, so the charge and the liner's explicit step both run on them.
add_library(tumbler_execution INTERFACE)
target_include_directories(tumbler_execution INTERFACE execution/include)
target_link_libraries(tumbler_execution INTERFACE OpenMP::OpenMP_CXX)

add_library(tumbler_charge STATIC
  src/charge_solver.cc
  src/contact_calibration.cc
  src/cpu/cpu_backend.cc
  src/lattice_fill.cc
  src/sph_fluid.cc
  src/cpu/cpu_sph_backend.cc
)
target_include_directories(tumbler_charge PUBLIC include PRIVATE src)
target_link_libraries(tumbler_charge PUBLIC tumbler_execution)
if(TUMBLER_PRECISION STREQUAL "single")
  target_compile_definitions(tumbler_charge PUBLIC TUMBLER_PRECISION_SINGLE)
endif()

if(TUMBLER_HAVE_CUDA)
  target_sources(tumbler_charge PRIVATE src/cuda/cuda_backend.cu src/cuda/cuda_sph_backend.cu)
  target_compile_definitions(tumbler_charge PUBLIC TUMBLER_HAVE_CUDA)
  target_link_libraries(tumbler_charge PUBLIC CUDA::cudart)
  target_compile_options(tumbler_charge PRIVATE
    $<$<COMPILE_LANGUAGE:CUDA>:--extended-lambda --expt-relaxed-constexpr -Xcompiler=-fopenmp>)
  set_target_properties(tumbler_charge PROPERTIES CUDA_SEPARABLE_COMPILATION OFF)
  # The SPH's neighbour passes are latency-bound at 92-107 registers a thread (23-29% of warps
  # active on an H200); capped at 64 they run 35-38% faster (validation/perf/RESULTS.md).
  set_source_files_properties(src/cuda/cuda_sph_backend.cu PROPERTIES COMPILE_OPTIONS
                              -maxrregcount=64)
endif()
