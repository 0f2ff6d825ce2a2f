# coupling/: the mill case and, beside the charge, the run program.
# tumbler_mill (mill_case.cc) needs only the charge and meshes libraries, so the charge
# benchmark can use it in a charge-only build on the GPU machine.
add_library(tumbler_mill STATIC src/mill_case.cc src/angle_binned_signal.cc src/signature_features.cc)
target_include_directories(tumbler_mill PUBLIC include)
target_link_libraries(tumbler_mill PUBLIC tumbler_charge tumbler_meshes)

if(NOT TUMBLER_CHARGE_ONLY)
  include(output.cmake)
  include(program.cmake)
endif()
