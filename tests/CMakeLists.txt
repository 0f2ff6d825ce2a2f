include(GoogleTest)
# Test labels: unit (fast, closed forms), case (short whole-case regressions: the .prm/.output
# pairs of tests/cases and the coupled runs), gpu (needs a CUDA device; skips itself where none
# exists), validation (long, not in CI).
# Every test writes under a folder of its own in <build>/tests/work, removed when it passes
# (support/test_work_dir.h); nothing goes to /tmp.
add_compile_definitions(TUMBLER_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
include_directories(${CMAKE_CURRENT_SOURCE_DIR}/support)
add_subdirectory(charge)
add_subdirectory(structure)
add_subdirectory(coupling)  # its case-file tests in the lean build too
if(NOT TUMBLER_LEAN)
  add_subdirectory(meshes)
  add_subdirectory(signal)
endif()
if(TARGET tumbler)  # a lean build without HDF5 has no program
  add_subdirectory(cases)  # the lean build: the `tumbler run` cases
  # The case-file reference page is the program's own listing.
  add_test(NAME docs.case_file_reference
           COMMAND ${CMAKE_COMMAND} -DTUMBLER=$<TARGET_FILE:tumbler>
                   -DPAGE=${PROJECT_SOURCE_DIR}/docs/case_file_reference.md
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_case_file_reference.cmake)
  set_tests_properties(docs.case_file_reference PROPERTIES LABELS unit)
endif()
