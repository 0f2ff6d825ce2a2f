# Whole-case regressions, as Lethe pairs them: <name>.prm (a case a user can read and rerun, its
# header says what it checks) and <name>.output (the summary `tumbler run` prints, less paths,
# version and wall times), compared with numdiff at the tolerances given here.
# `cmake --build build --target update_case_outputs` rewrites every .output from the current build.
# The lean build (no deal.II: no `tumbler liner`) runs the `run` cases where numdiff is found.
if(TUMBLER_LEAN)
  find_program(TUMBLER_NUMDIFF numdiff)
  if(NOT TUMBLER_NUMDIFF)
    message(STATUS "Tumbler: no numdiff, the whole-case regressions are left out")
    return()
  endif()
else()
  find_program(TUMBLER_NUMDIFF numdiff REQUIRED)
endif()

set(_tumbler_cases)
function(tumbler_case name subcommand label absolute relative)
  add_test(NAME case.${name}
           COMMAND ${CMAKE_COMMAND} -DTUMBLER=$<TARGET_FILE:tumbler> -DSUBCOMMAND=${subcommand}
                   -DCASE=${CMAKE_CURRENT_SOURCE_DIR}/${name}.prm -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${name}
                   -DNUMDIFF=${TUMBLER_NUMDIFF} -DABSOLUTE=${absolute} -DRELATIVE=${relative}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_case.cmake)
  set_tests_properties(case.${name} PROPERTIES LABELS ${label} TIMEOUT 1800)
  set(_tumbler_cases ${_tumbler_cases} ${name}:${subcommand} PARENT_SCOPE)
endfunction()

# The runs are the same bit for bit on any thread count; the tolerances allow the last printed
# digit to move with another build of the maths library.
tumbler_case(default_rigid_slice run case 0.11 1e-3)
tumbler_case(wet_small_mill run case 0.11 1e-3)
if(NOT TUMBLER_LEAN)
  tumbler_case(liner_static_pressure liner case 0.11 1e-3)
endif()

set(_update_commands)
foreach(entry IN LISTS _tumbler_cases)
  string(REPLACE ":" ";" entry ${entry})
  list(GET entry 0 name)
  list(GET entry 1 subcommand)
  list(APPEND _update_commands
       COMMAND ${CMAKE_COMMAND} -DTUMBLER=$<TARGET_FILE:tumbler> -DSUBCOMMAND=${subcommand} -DCASE=${CMAKE_CURRENT_SOURCE_DIR}/${name}.prm
               -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${name} -DNUMDIFF=${TUMBLER_NUMDIFF} -DABSOLUTE=0 -DRELATIVE=0
               -DUPDATE=ON -P ${CMAKE_CURRENT_SOURCE_DIR}/run_case.cmake)
endforeach()
add_custom_target(update_case_outputs ${_update_commands} DEPENDS tumbler
                  COMMENT "Rewriting the expected outputs of tests/cases from this build")
