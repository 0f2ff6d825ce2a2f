# The deal.II finite-element model of the liner (tumbler_structure). deal.II appears only in the
# sources; the public header liner_model.h needs MPI's header alone.
include_guard(GLOBAL)
include(${PROJECT_SOURCE_DIR}/cmake/deal_ii.cmake)

add_library(tumbler_structure STATIC
  ${CMAKE_CURRENT_LIST_DIR}/src/liner_model_setup.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/liner_model_step.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/liner_model_measures.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/liner_model_stability.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/static_solver.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/matrix_free_force.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/liner_output.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/liner_probes.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/surface_load.cc
)
target_include_directories(tumbler_structure PUBLIC ${CMAKE_CURRENT_LIST_DIR}/include)
target_link_libraries(tumbler_structure PUBLIC tumbler_structure_material tumbler_meshes tumbler_deal_ii
                      PRIVATE tumbler_structure_explicit OpenMP::OpenMP_CXX)
# deal.II 9.4's FEEvaluation::read_dof_values binds a reference to the null pointer it keeps for
# the components of a non-block vector past the first (it never reads through it): the
# sanitizer build leaves the null check out of the one file that instantiates it.
if(TUMBLER_SANITIZE)
  set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/src/matrix_free_force.cc PROPERTIES
                              COMPILE_OPTIONS -fno-sanitize=null)
endif()
