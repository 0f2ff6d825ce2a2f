# The `tumbler` program and its case-file layer (deal.II ParameterHandler).
include_guard(GLOBAL)
include(${PROJECT_SOURCE_DIR}/cmake/deal_ii.cmake)
find_package(fmt REQUIRED)
find_package(CLI11 QUIET)

add_library(tumbler_case STATIC
  ${CMAKE_CURRENT_LIST_DIR}/src/case_parameters.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/charge_containment.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/charge_field_average.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/coupling_case.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/energy_ledger.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/liner_coupler.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/liner_wear_map.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/mill_run.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/liner_case.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/liner_mesh_command.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/liner_run.cc)
target_include_directories(tumbler_case PUBLIC ${CMAKE_CURRENT_LIST_DIR}/include)
target_link_libraries(tumbler_case PUBLIC tumbler_mill tumbler_output tumbler_structure fmt::fmt)
target_compile_definitions(tumbler_case PRIVATE
  TUMBLER_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/validation/plot/plot_run.py"
  TUMBLER_VERSION="${PROJECT_VERSION}")
target_link_libraries(tumbler_case PUBLIC tumbler_deal_ii)

add_executable(tumbler ${CMAKE_CURRENT_LIST_DIR}/src/main.cc)
target_link_libraries(tumbler PRIVATE tumbler_case)
set_target_properties(tumbler PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
