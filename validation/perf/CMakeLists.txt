# Every JSON line names the build it came from (and the host's processor).
if(TUMBLER_NATIVE)
  set(_host_code native)
else()
  set(_host_code portable)
endif()
set(TUMBLER_BUILD_LABEL
    "${CMAKE_BUILD_TYPE} ${_host_code} ${TUMBLER_PRECISION} ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} cuda=${TUMBLER_HAVE_CUDA}")

# Benchmarks print rates as JSON lines; they are never timed tests.
add_executable(charge_benchmark charge_benchmark.cc)
target_link_libraries(charge_benchmark PRIVATE tumbler_case)
target_compile_definitions(charge_benchmark PRIVATE TUMBLER_BUILD_LABEL="${TUMBLER_BUILD_LABEL}")

# The liner's explicit step without deal.II, CPU or CUDA (the charge library names the device).
add_executable(explicit_liner_benchmark explicit_liner_benchmark.cc)
target_link_libraries(explicit_liner_benchmark PRIVATE tumbler_structure_explicit tumbler_charge
                      OpenMP::OpenMP_CXX)
target_compile_definitions(explicit_liner_benchmark PRIVATE
                           TUMBLER_BUILD_LABEL="${TUMBLER_BUILD_LABEL}")

if(NOT TUMBLER_LEAN)
  add_executable(liner_benchmark liner_benchmark.cc)
  target_link_libraries(liner_benchmark PRIVATE tumbler_structure tumbler_structure_explicit
                        OpenMP::OpenMP_CXX)
  target_compile_definitions(liner_benchmark PRIVATE TUMBLER_BUILD_LABEL="${TUMBLER_BUILD_LABEL}")
endif()

# The slurry's SPH step (the charge library's fluid), CPU or CUDA.
add_executable(sph_benchmark sph_benchmark.cc)
target_link_libraries(sph_benchmark PRIVATE tumbler_charge OpenMP::OpenMP_CXX)
target_compile_definitions(sph_benchmark PRIVATE TUMBLER_BUILD_LABEL="${TUMBLER_BUILD_LABEL}")
