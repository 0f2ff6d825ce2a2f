add_subdirectory(perf)

# Experiments that print what happens (no assertions), built only on request.
if(NOT TUMBLER_LEAN)
  add_executable(small_ball_under_impact EXCLUDE_FROM_ALL experiments/small_ball_under_impact.cc)
  target_link_libraries(small_ball_under_impact PRIVATE tumbler_app)
endif()

# Long validation cases (label `validation`, never in CI's `unit|case|gpu`).
if(NOT TUMBLER_LEAN AND TUMBLER_BUILD_TESTS)
  add_test(NAME validation.pilot_mill_rigid
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/pilot_mill_rigid/run.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_BINARY_DIR}/validation/pilot_mill_rigid)
  set_tests_properties(validation.pilot_mill_rigid PROPERTIES LABELS validation TIMEOUT 14400)
  # Two-way coupled: the deformable rubber liner and the same case with a rigid liner.
  add_test(NAME validation.pilot_mill_coupled
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/pilot_mill_coupled/run.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_BINARY_DIR}/validation/pilot_mill_coupled)
  set_tests_properties(validation.pilot_mill_coupled PROPERTIES LABELS validation TIMEOUT 43200)
  # The same small mill dry and wet (the SPH pulp).
  add_test(NAME validation.slurry_small_mill
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurry_small_mill/run.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_BINARY_DIR}/validation/slurry_small_mill)
  set_tests_properties(validation.slurry_small_mill PROPERTIES LABELS validation TIMEOUT 14400)
endif()
