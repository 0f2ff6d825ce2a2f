# The two-way charge-liner exchange: planning it and doing it (the explicit liner, no deal.II; the
# per-vertex work on the liner's backend, surface_link.h), and the pulp's exchange with the charge
# (the SPH fluid); where deal.II is built, the deal.II model that mirrors the liner for its frames
# and statics.
add_library(tumbler_exchange STATIC src/exchange_plan.cc src/liner_coupler.cc src/slurry_coupler.cc
                                    src/cpu/surface_link_cpu.cc)
target_include_directories(tumbler_exchange PUBLIC include)
target_link_libraries(tumbler_exchange PUBLIC tumbler_case tumbler_structure_explicit fmt::fmt
                      PRIVATE OpenMP::OpenMP_CXX)
if(TUMBLER_HAVE_CUDA)
  target_sources(tumbler_exchange PRIVATE src/cuda/surface_link_cuda.cu)
  target_compile_options(tumbler_exchange PRIVATE
    $<$<COMPILE_LANGUAGE:CUDA>:--extended-lambda --expt-relaxed-constexpr -Xcompiler=-fopenmp>)
endif()
if(NOT TUMBLER_LEAN)
  target_sources(tumbler_exchange PRIVATE src/liner_output_model.cc)
  target_link_libraries(tumbler_exchange PUBLIC tumbler_structure)
endif()
