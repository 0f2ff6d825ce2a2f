cmake_minimum_required(VERSION 3.25)
project(Tumbler VERSION 0.1.0 LANGUAGES CXX)

# ---------------------------------------------------------------------------
# Options
# ---------------------------------------------------------------------------
# TUMBLER_LEAN: build without deal.II, VTK and MPI: the charge, the explicit liner,
#   the meshes, the case, the coupler, the result file and `tumbler run` (no
#   frames, no `mesh` or `liner` command), their tests and benchmarks. Needs a
#   C++17 compiler, OpenMP, Eigen, fmt, CLI11, the serial HDF5 and (optionally)
#   CUDA; this is the configuration for a CUDA host that has no deal.II, VTK or
#   parallel HDF5.
# TUMBLER_CUDA: AUTO uses the CUDA toolkit when CMake finds nvcc, ON requires
#   it, OFF builds the CPU backend only.
# TUMBLER_PRECISION: floating-point type of the charge solver (double|single).
#   Every published figure names the precision it was measured with.
# TUMBLER_SANITIZE: build everything with AddressSanitizer and
#   UndefinedBehaviorSanitizer (host code only).
# TUMBLER_NATIVE: compile the host code for the build machine's processor
#   (-march=native), as GROMACS picks the build host's SIMD: the liner's cell loop
#   then runs in the widest lanes it has (8 with AVX-512, 2.4x the portable build).
#   OFF for a binary that must run on other x86-64 machines. Either way floating-point
#   contraction is off (-ffp-contract=off), so that a cell's force in SIMD lanes is its
#   scalar force bit for bit, and (with GCC's SLP vectoriser off, below) a native and a
#   portable build give the same rigid runs bit for bit (measured; docs/building.md).
option(TUMBLER_LEAN "Build without deal.II, VTK and MPI: the charge, the explicit liner, the coupler and tumbler run without frames" OFF)
set(TUMBLER_CUDA "AUTO" CACHE STRING "Build the CUDA backend: AUTO, ON or OFF")
set_property(CACHE TUMBLER_CUDA PROPERTY STRINGS AUTO ON OFF)
set(TUMBLER_PRECISION "double" CACHE STRING "Charge solver precision: double or single")
set_property(CACHE TUMBLER_PRECISION PROPERTY STRINGS double single)
option(TUMBLER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TUMBLER_NATIVE "Compile the host code for the build machine's processor" ON)
option(TUMBLER_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TUMBLER_BUILD_BENCHMARKS "Build the benchmarks in validation/perf" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# ---------------------------------------------------------------------------
# CUDA
# ---------------------------------------------------------------------------
set(TUMBLER_HAVE_CUDA OFF)
if(NOT TUMBLER_CUDA STREQUAL "OFF")
  if(NOT CMAKE_CUDA_COMPILER AND EXISTS /usr/local/cuda/bin/nvcc)
    set(CMAKE_CUDA_COMPILER /usr/local/cuda/bin/nvcc)
  endif()
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
      # Hopper (H100/H200) by default; override for other cards.
      set(CMAKE_CUDA_ARCHITECTURES 90)
    endif()
    enable_language(CUDA)
    set(CMAKE_CUDA_STANDARD 17)
    set(CMAKE_CUDA_STANDARD_REQUIRED ON)
    find_package(CUDAToolkit REQUIRED)
    set(TUMBLER_HAVE_CUDA ON)
  elseif(TUMBLER_CUDA STREQUAL "ON")
    message(FATAL_ERROR "TUMBLER_CUDA=ON but no CUDA compiler was found")
  endif()
endif()
message(STATUS "Tumbler: CUDA backend ${TUMBLER_HAVE_CUDA}, precision ${TUMBLER_PRECISION}")

enable_language(C)  # HDF5's C library (and the MPI C bindings that parallel HDF5 needs)
find_package(OpenMP REQUIRED COMPONENTS CXX)

if(TUMBLER_SANITIZE)
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fsanitize=address,undefined>
                      $<$<COMPILE_LANGUAGE:CXX>:-fno-omit-frame-pointer>
                      $<$<COMPILE_LANGUAGE:CXX>:-fno-sanitize-recover=undefined>)
  add_link_options(-fsanitize=address,undefined)
endif()

add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wall> $<$<COMPILE_LANGUAGE:CXX>:-Wextra>)

# No fused multiply-add contraction in any build: a fused a*b+c rounds once, and the compiler
# fuses differently in the lanes and in the scalar path (and per instruction set).
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off>)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12's SLP vectoriser fuses a pair a*b - c*d, e*f + g*h into vfmaddsub/vfmsubadd even
  # with -ffp-contract=off wherever the target has FMA (AVX-512F carries it too), so a native
  # build rounded otherwise than a portable one. Without SLP the two builds give the same rigid runs
  # bit for bit; the charge and liner benchmarks showed no cost (docs/building.md).
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fno-tree-slp-vectorize>)
endif()
if(TUMBLER_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native TUMBLER_COMPILER_HAS_MARCH_NATIVE)
  if(NOT TUMBLER_COMPILER_HAS_MARCH_NATIVE)
    message(FATAL_ERROR "TUMBLER_NATIVE=ON but the C++ compiler does not accept -march=native; "
                        "configure with -DTUMBLER_NATIVE=OFF")
  endif()
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-march=native>)
endif()
message(STATUS "Tumbler: host code for ${CMAKE_SYSTEM_PROCESSOR}, native ${TUMBLER_NATIVE}")

# ---------------------------------------------------------------------------
# Parts
# ---------------------------------------------------------------------------
# charge and meshes need nothing but the compiler (and CUDA); the structure's material laws and
# explicit liner add Eigen; the case, coupler, result file and program add fmt, CLI11 and HDF5.
# All of them build in the lean configuration. The structure's deal.II model, the frames (VTK)
# and the `mesh` and `liner` commands need deal.II, VTK and MPI.
add_subdirectory(charge)
add_subdirectory(meshes)
add_subdirectory(structure)
add_subdirectory(coupling)

if(TUMBLER_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()

if(TUMBLER_BUILD_BENCHMARKS)
  add_subdirectory(validation)
endif()
