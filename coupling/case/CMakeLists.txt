# The case: its parameters (deal.II ParameterHandler, one declare/parse per subsection beside its
# plain struct), the mill model builder and the liner's meshes. In the lean build only the
# model builder (no deal.II).
add_library(tumbler_case STATIC src/mill_case.cc)
target_include_directories(tumbler_case PUBLIC include)
target_link_libraries(tumbler_case PUBLIC tumbler_charge tumbler_meshes)
if(NOT TUMBLER_LEAN)
  include(${PROJECT_SOURCE_DIR}/cmake/deal_ii.cmake)
  target_sources(tumbler_case PRIVATE
    src/case_parameters.cc
    src/coupling_case.cc
    src/liner_case.cc
    src/liner_mesh.cc
    src/mill_case_parameters.cc
    src/run_options.cc)
  target_link_libraries(tumbler_case PUBLIC tumbler_structure tumbler_deal_ii fmt::fmt)
endif()
