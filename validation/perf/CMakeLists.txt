# Benchmarks print rates as JSON lines; they are never timed tests.
add_executable(charge_benchmark charge_benchmark.cc)
target_link_libraries(charge_benchmark PRIVATE tumbler_mill)

if(NOT TUMBLER_CHARGE_ONLY)
  add_executable(liner_benchmark liner_benchmark.cc)
  target_link_libraries(liner_benchmark PRIVATE tumbler_structure OpenMP::OpenMP_CXX)
endif()
