# Tumbler - tests of tumbler_output (result file, VTK output, plot script).
# include()d by tests/coupling/CMakeLists.txt; needs GTest found and
# include(GoogleTest) done by the including project, and the target
# tumbler_output (coupling/output.cmake).
add_executable(test_output ${CMAKE_CURRENT_LIST_DIR}/test_output.cc)
target_link_libraries(test_output PRIVATE tumbler_output GTest::gtest_main)
target_compile_definitions(test_output PRIVATE
  TUMBLER_PLOT_SCRIPT="${CMAKE_CURRENT_LIST_DIR}/../../validation/plot/plot_run.py")
gtest_discover_tests(test_output PROPERTIES LABELS unit)
