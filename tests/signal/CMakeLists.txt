# Sensor signals: the DAQ chain, the record format and the comparison of records.
add_executable(test_signal test_signal.cc)
target_include_directories(test_signal PRIVATE ${PROJECT_SOURCE_DIR}/tests/coupling)
target_link_libraries(test_signal PRIVATE tumbler_signal GTest::gtest_main)
gtest_discover_tests(test_signal PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The two commands through the program: on a result file of a coupled run's layout, and on the
# stiff-rubber runs' own result (after their fixture, before the comparison removes them).
add_executable(test_signal_commands test_signal_commands.cc)
target_include_directories(test_signal_commands PRIVATE ${PROJECT_SOURCE_DIR}/tests/coupling)
target_link_libraries(test_signal_commands PRIVATE tumbler_signal GTest::gtest_main)
target_compile_definitions(test_signal_commands PRIVATE
  TUMBLER_EXECUTABLE="$<TARGET_FILE:tumbler>"
  TUMBLER_COUPLED_RESULT="${CMAKE_BINARY_DIR}/tests/work/CoupledRun.StiffRubberRealizations/stiff_rubber_0_15/result.h5")
gtest_discover_tests(test_signal_commands TEST_FILTER "-*OnACoupledRunsResult" PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
add_test(NAME SignalCommand.OnACoupledRunsResult
         COMMAND test_signal_commands --gtest_filter=SignalCommand.OnACoupledRunsResult)
set_tests_properties(SignalCommand.OnACoupledRunsResult PROPERTIES
                     LABELS case FIXTURES_REQUIRED stiff_rubber_runs)
