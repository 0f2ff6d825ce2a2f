# Runs one case of tests/cases (a .prm and its expected .output, as Lethe's application tests
# pair them) and compares the program's printed summary with the expected one by numdiff.
#   cmake -DTUMBLER=... -DSUBCOMMAND=run|liner -DCASE=<dir>/<name>.prm -DWORK=<folder> -DNUMDIFF=...
#         -DABSOLUTE=.. -DRELATIVE=.. [-DUPDATE=ON] -P run_case.cmake
# The summary is what `tumbler run --quiet` (or `tumbler liner`) prints, less the lines that name paths, the version
# or the wall time. The run writes under WORK, which is removed when the case passes. With
# UPDATE=ON the expected .output is written instead of compared.
cmake_minimum_required(VERSION 3.25)
foreach(v TUMBLER SUBCOMMAND CASE WORK NUMDIFF ABSOLUTE RELATIVE)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run_case.cmake: -D${v}=... is required")
  endif()
endforeach()
get_filename_component(name ${CASE} NAME_WE)
get_filename_component(dir ${CASE} DIRECTORY)
set(expected ${dir}/${name}.output)

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(quiet)
if(SUBCOMMAND STREQUAL "run")
  set(quiet --quiet)  # no progress bar; `tumbler liner --quiet` would print nothing
endif()
execute_process(COMMAND ${TUMBLER} ${SUBCOMMAND} ${CASE} ${quiet}
                WORKING_DIRECTORY ${WORK}
                OUTPUT_VARIABLE printed ERROR_VARIABLE errors RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${name}: tumbler ${SUBCOMMAND} exited with ${status}\n${printed}\n${errors}")
endif()

# Line by line without CMake lists (the summary's own semicolons would split them): each line
# that names a path, the version or a wall time goes, and blank lines with it.
set(summary "\n${printed}")
string(REGEX REPLACE "\n(Tumbler |  wrote )[^\n]*" "" summary "${summary}")
string(REGEX REPLACE "\n[^\n]*(particle-steps/s|wall time)[^\n]*" "" summary "${summary}")
string(REGEX REPLACE "\n\n+" "\n" summary "${summary}")
string(REGEX REPLACE "^\n" "" summary "${summary}")

if(UPDATE)
  file(WRITE ${expected} "${summary}")
  message(STATUS "${name}: wrote ${expected}")
  return()
endif()
file(WRITE ${WORK}/${name}.output "${summary}")
execute_process(COMMAND ${NUMDIFF} -q -a ${ABSOLUTE} -r ${RELATIVE} ${expected} ${WORK}/${name}.output
                RESULT_VARIABLE differ)
if(NOT differ EQUAL 0)
  execute_process(COMMAND ${NUMDIFF} -a ${ABSOLUTE} -r ${RELATIVE} ${expected} ${WORK}/${name}.output
                  OUTPUT_VARIABLE report)
  message(FATAL_ERROR "${name}: the summary differs from ${expected} beyond absolute ${ABSOLUTE}, relative "
                      "${RELATIVE} (the run is kept in ${WORK}):\n${report}")
endif()
file(REMOVE_RECURSE ${WORK})
