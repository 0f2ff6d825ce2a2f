# The case: its grammar and patterns (parameter_tree.h), one declare/parse per subsection beside
# its plain struct, the mill model builder and the liner's meshes. Plain C++ (no deal.II), so a
# case reads the same in the lean build.
add_library(tumbler_case STATIC
  src/case_parameters.cc
  src/coupling_case.cc
  src/liner_case.cc
  src/liner_mesh.cc
  src/mill_case.cc
  src/mill_case_parameters.cc
  src/parameter_tree.cc
  src/run_options.cc
  src/slurry_case.cc)
target_include_directories(tumbler_case PUBLIC include)
target_link_libraries(tumbler_case PUBLIC tumbler_charge tumbler_meshes tumbler_structure_material
                      PRIVATE fmt::fmt)
