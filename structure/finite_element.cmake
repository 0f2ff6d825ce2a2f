# The deal.II finite-element model of the liner (tumbler_structure). deal.II appears only in the
# sources; the public header liner_model.h needs MPI's header alone.
include_guard(GLOBAL)
find_package(deal.II 9.4 REQUIRED HINTS /usr/share/cmake/deal.II)
find_package(Eigen3 REQUIRED NO_MODULE)

add_library(tumbler_structure STATIC
  ${CMAKE_CURRENT_LIST_DIR}/src/liner_model.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/static_solver.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/matrix_free_force.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/liner_output.cc
  ${CMAKE_CURRENT_LIST_DIR}/src/surface_load.cc
)
target_include_directories(tumbler_structure PUBLIC ${CMAKE_CURRENT_LIST_DIR}/include)
# deal.II 9.4's deal_ii_setup_target() uses the plain target_link_libraries signature; link its
# libraries and include directories directly instead (as coupling/program.cmake does).
target_include_directories(tumbler_structure SYSTEM PUBLIC ${DEAL_II_INCLUDE_DIRS})
target_link_libraries(tumbler_structure PUBLIC tumbler_structure_material tumbler_meshes
                      ${DEAL_II_LIBRARIES_RELEASE} PRIVATE Eigen3::Eigen)
