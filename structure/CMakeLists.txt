# structure/: the rubber liner.
# - tumbler_structure_material: the material laws on 3x3 tensors, the cell kernels (kernel/:
#   hex_cell_kernel.h, cell_lanes.h, volume_power.h; host and device), and what both liner models
#   share (liner_types.h, liner_mesh_topology.h, explicit_step_rules.h). Plain C++; the laws and
#   kernels include each other's headers, so this one target carries both folders.
# - tumbler_structure_explicit (explicit/): the explicit time loop from the hex mesh over the
#   execution policies, CPU and CUDA; needs Eigen (the cells' eigenvalue bound), no deal.II.
# - tumbler_structure (finite_element.cmake): the deal.II model (static solves, MPI, output).
add_library(tumbler_structure_material STATIC
  src/hyperelastic_material.cc
  src/liner_measures.cc
  src/liner_types.cc
  src/liner_mesh_topology.cc
  src/explicit_step_rules.cc
)
target_include_directories(tumbler_structure_material PUBLIC include kernel/include)
target_compile_features(tumbler_structure_material PUBLIC cxx_std_17)
target_link_libraries(tumbler_structure_material PUBLIC tumbler_meshes tumbler_execution)

find_package(Eigen3 REQUIRED NO_MODULE)
# - tumbler_structure_shell (shell/): the steel shell as a Fourier-resolved elastic ring, stepped
#   exactly mode by mode (ring_shell.h); plain C++ and Eigen.
add_library(tumbler_structure_shell STATIC shell/src/ring_shell.cc)
target_include_directories(tumbler_structure_shell PUBLIC shell/include)
target_link_libraries(tumbler_structure_shell PUBLIC tumbler_structure_material PRIVATE Eigen3::Eigen)
set_source_files_properties(shell/src/ring_shell.cc PROPERTIES COMPILE_DEFINITIONS EIGEN_DONT_VECTORIZE)

add_library(tumbler_structure_explicit STATIC
  explicit/src/cell_eigenvalue.cc
  explicit/src/explicit_liner.cc
  explicit/src/explicit_liner_measures.cc
  explicit/src/explicit_liner_setup.cc
  explicit/src/cpu/explicit_liner_cpu.cc
)
target_include_directories(tumbler_structure_explicit PUBLIC explicit/include)
target_link_libraries(tumbler_structure_explicit PUBLIC tumbler_structure_material
                      tumbler_structure_shell PRIVATE Eigen3::Eigen OpenMP::OpenMP_CXX)
# Eigen serves the 24x24 cell eigenvalue solves of the critical step (every cell at setup, the
# strained ones for the current state), where SIMD does not matter; unvectorized it also avoids
# GCC 12's false "uninitialized" warnings inside Eigen's AVX-512 reductions in a native build.
set_source_files_properties(explicit/src/cell_eigenvalue.cc PROPERTIES
                            COMPILE_DEFINITIONS EIGEN_DONT_VECTORIZE)
if(TUMBLER_HAVE_CUDA)
  target_sources(tumbler_structure_explicit PRIVATE explicit/src/cuda/explicit_liner_cuda.cu)
  target_compile_definitions(tumbler_structure_explicit PRIVATE TUMBLER_HAVE_CUDA)
  target_link_libraries(tumbler_structure_explicit PUBLIC CUDA::cudart)
  target_compile_options(tumbler_structure_explicit PRIVATE
    $<$<COMPILE_LANGUAGE:CUDA>:--extended-lambda --expt-relaxed-constexpr -Xcompiler=-fopenmp>)
  # A cap on the registers of the liner's kernels (0: none). The cell force takes 255 registers a
  # thread, 8 warps an SM; capped at 128 or 64 it spills and runs 1.2-2.6 times slower on an H200
  # (validation/perf/gpu_liner_step_batch.sh), so none is the default.
  set(TUMBLER_LINER_CUDA_REGISTERS 0 CACHE STRING "-maxrregcount of the explicit liner's CUDA file (0: none)")
  if(TUMBLER_LINER_CUDA_REGISTERS GREATER 0)
    set_source_files_properties(explicit/src/cuda/explicit_liner_cuda.cu PROPERTIES COMPILE_OPTIONS
                                -maxrregcount=${TUMBLER_LINER_CUDA_REGISTERS})
  endif()
endif()

if(NOT TUMBLER_LEAN)
  include(finite_element.cmake)
endif()
