# structure/: the rubber liner. The material laws (tumbler_structure_material) are plain C++ on
# 3x3 tensors and need nothing else; the finite-element model (tumbler_structure) needs deal.II.
add_library(tumbler_structure_material STATIC
  src/hyperelastic_material.cc
)
target_include_directories(tumbler_structure_material PUBLIC include)
target_compile_features(tumbler_structure_material PUBLIC cxx_std_17)

if(NOT TUMBLER_CHARGE_ONLY)
  include(finite_element.cmake)
endif()
