# Tests of tumbler_io (result file, VTK output) and of the plotting module on result files.
add_executable(test_output ${CMAKE_CURRENT_LIST_DIR}/test_output.cc)
target_link_libraries(test_output PRIVATE tumbler_io GTest::gtest_main)
target_compile_definitions(test_output PRIVATE
  TUMBLER_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/coupling/plot/plot_run.py")
gtest_discover_tests(test_output PROPERTIES LABELS unit)
