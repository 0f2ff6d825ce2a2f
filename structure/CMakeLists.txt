# structure/: the rubber liner. The material laws (tumbler_structure_material) are plain C++ on
# 3x3 tensors and need nothing else; the finite-element model (tumbler_structure) needs deal.II.
add_library(tumbler_structure_material STATIC
  src/hyperelastic_material.cc
)
# kernel/: the deal.II-free cell kernel headers (hex_cell_kernel.h, cell_lanes.h, volume_power.h),
# the explicit step's per-cell laws over plain arrays; they and the material laws include each
# other's headers, so this one target carries both folders.
target_include_directories(tumbler_structure_material PUBLIC include kernel/include)
target_compile_features(tumbler_structure_material PUBLIC cxx_std_17)

if(NOT TUMBLER_CHARGE_ONLY)
  include(finite_element.cmake)
endif()
