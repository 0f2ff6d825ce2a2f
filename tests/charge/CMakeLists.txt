add_executable(test_charge
  test_contact_closed_forms.cc
  test_sliding_to_rolling.cc
  test_smooth_triangle_wall.cc
  test_conservation.cc
  test_backend_parity.cc
  test_wall_wear.cc
  test_tangential_law.cc
  test_contact_coefficients.cc
  test_one_sided_wall.cc
  test_steady_state.cc
  test_periodic_grid.cc
  test_checkpoint.cc
  test_sph_laws.cc
  test_sph_flows.cc
  test_sph_dam_break.cc
  test_sph_ball_coupling.cc
  test_sph_checkpoint.cc
  test_sph_porous.cc
)
target_link_libraries(test_charge PRIVATE tumbler_charge GTest::gtest_main)
target_include_directories(test_charge PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(test_charge TEST_FILTER "-*Gpu*" PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
gtest_discover_tests(test_charge TEST_FILTER "*Gpu*" TEST_SUFFIX .gpu PROPERTIES LABELS gpu DISCOVERY_TIMEOUT 60)
