# The case-file reference page (docs/case_file_reference.md) holds `tumbler print-parameters`
# verbatim in its one ```text block; this fails when the page and the program differ.
#   cmake -DTUMBLER=... -DPAGE=.../docs/case_file_reference.md -P check_case_file_reference.cmake
cmake_minimum_required(VERSION 3.25)
execute_process(COMMAND ${TUMBLER} print-parameters OUTPUT_VARIABLE printed RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "tumbler print-parameters exited with ${status}")
endif()
file(READ ${PAGE} page)
string(FIND "${page}" "```text\n" start)
string(FIND "${page}" "\n```\n" end REVERSE)
if(start EQUAL -1 OR end EQUAL -1 OR end LESS start)
  message(FATAL_ERROR "${PAGE} has no ```text block")
endif()
math(EXPR start "${start} + 8")
math(EXPR length "${end} + 1 - ${start}")
string(SUBSTRING "${page}" ${start} ${length} documented)
if(NOT documented STREQUAL printed)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/print-parameters.txt "${printed}")
  message(FATAL_ERROR "${PAGE} differs from `tumbler print-parameters` (written to "
                      "${CMAKE_CURRENT_BINARY_DIR}/print-parameters.txt); run "
                      "scripts/update_case_file_reference.sh and commit the page")
endif()
