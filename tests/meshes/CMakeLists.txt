# Unit tests of the liner geometry and wall meshes.
include(GoogleTest)
add_executable(test_meshes
  test_gmsh.cc
  test_hex_mesh.cc
  test_liner_profile.cc
  test_profile_outline.cc
  test_stl.cc
  test_surface_mesh.cc
)
target_link_libraries(test_meshes PRIVATE tumbler_meshes GTest::gtest_main)
gtest_discover_tests(test_meshes PROPERTIES LABELS unit)
