# The two-way charge-liner exchange: planning it and doing it.
add_library(tumbler_exchange STATIC src/exchange_plan.cc src/liner_coupler.cc)
target_include_directories(tumbler_exchange PUBLIC include)
target_link_libraries(tumbler_exchange PUBLIC tumbler_case tumbler_structure tumbler_structure_explicit
                      fmt::fmt)
