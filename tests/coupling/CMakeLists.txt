include(${CMAKE_CURRENT_SOURCE_DIR}/output_tests.cmake)

# Case files and the tumbler program: bad input is rejected with the parameter and line.
add_executable(test_case_input test_case_input.cc)
target_link_libraries(test_case_input PRIVATE tumbler_case GTest::gtest_main)
target_compile_definitions(test_case_input PRIVATE TUMBLER_EXECUTABLE="$<TARGET_FILE:tumbler>")
gtest_discover_tests(test_case_input PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(test_mill_case test_mill_case.cc test_charge_containment.cc)
target_link_libraries(test_mill_case PRIVATE tumbler_case GTest::gtest_main)
gtest_discover_tests(test_mill_case PROPERTIES LABELS case DISCOVERY_TIMEOUT 60)

# The deformable liner's case subsections, `tumbler mesh` and `tumbler liner` (MPI main).
add_executable(test_liner_command test_liner_command.cc ${PROJECT_SOURCE_DIR}/tests/structure/structure_test_main.cc)
target_link_libraries(test_liner_command PRIVATE tumbler_case GTest::gtest)
gtest_discover_tests(test_liner_command PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Lifter signals binned by angle and the signature's features (toe, shoulder, peaks, S1-S7).
add_executable(test_signature test_signature.cc)
target_link_libraries(test_signature PRIVATE tumbler_mill GTest::gtest_main)
gtest_discover_tests(test_signature PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The two-way charge-liner coupling (MPI main: the liner model needs MPI).
add_executable(test_coupled_run test_coupled_run.cc ${PROJECT_SOURCE_DIR}/tests/structure/structure_test_main.cc)
target_link_libraries(test_coupled_run PRIVATE tumbler_case GTest::gtest)
gtest_discover_tests(test_coupled_run PROPERTIES LABELS case DISCOVERY_TIMEOUT 60)
