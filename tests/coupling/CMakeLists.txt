# The case file's grammar and patterns, and the printed reference read back as a case.
add_executable(test_parameter_tree test_parameter_tree.cc)
target_link_libraries(test_parameter_tree PRIVATE tumbler_case GTest::gtest_main)
gtest_discover_tests(test_parameter_tree PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
# The exchange's per-vertex work, and on a CUDA host the exchange in device memory (label gpu).
add_executable(test_surface_link test_surface_link.cc)
target_link_libraries(test_surface_link PRIVATE tumbler_exchange GTest::gtest_main)
gtest_discover_tests(test_surface_link TEST_FILTER "-*Gpu*" PROPERTIES LABELS unit
                     DISCOVERY_TIMEOUT 60)
gtest_discover_tests(test_surface_link TEST_FILTER "*Gpu*" TEST_SUFFIX .gpu
                     PROPERTIES LABELS gpu DISCOVERY_TIMEOUT 60)
# A lifter's contact force split over its faces.
add_executable(test_lifter_faces test_lifter_faces.cc)
target_link_libraries(test_lifter_faces PRIVATE tumbler_analysis GTest::gtest_main)
gtest_discover_tests(test_lifter_faces PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

if(TUMBLER_LEAN)
  return()  # the rest runs the program, which needs deal.II, HDF5 and VTK
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/output_tests.cmake)

# Case files and the tumbler program: bad input is rejected with the parameter and line.
add_executable(test_case_input test_case_input.cc)
target_link_libraries(test_case_input PRIVATE tumbler_app GTest::gtest_main)
target_compile_definitions(test_case_input PRIVATE TUMBLER_EXECUTABLE="$<TARGET_FILE:tumbler>")
gtest_discover_tests(test_case_input PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# A coupled run's state in a checkpoint file, resumed bit for bit; files that do not fit.
add_executable(test_checkpoint_file test_checkpoint_file.cc)
target_link_libraries(test_checkpoint_file PRIVATE tumbler_io GTest::gtest_main)
gtest_discover_tests(test_checkpoint_file PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# `tumbler resume`: a run killed after a checkpoint and resumed ends as the uninterrupted one.
add_executable(test_resume test_resume.cc)
target_link_libraries(test_resume PRIVATE tumbler_io GTest::gtest_main)
target_compile_definitions(test_resume PRIVATE TUMBLER_EXECUTABLE="$<TARGET_FILE:tumbler>")
gtest_discover_tests(test_resume PROPERTIES LABELS case DISCOVERY_TIMEOUT 60)

# The containment check behind every power sample.
add_executable(test_charge_containment test_charge_containment.cc)
target_link_libraries(test_charge_containment PRIVATE tumbler_analysis GTest::gtest_main)
gtest_discover_tests(test_charge_containment PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The deformable liner's case subsections, `tumbler mesh` and `tumbler liner` (MPI main).
add_executable(test_liner_command test_liner_command.cc ${PROJECT_SOURCE_DIR}/tests/structure/structure_test_main.cc)
target_link_libraries(test_liner_command PRIVATE tumbler_app GTest::gtest)
gtest_discover_tests(test_liner_command TEST_FILTER "LinerCase.*" PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
gtest_discover_tests(test_liner_command TEST_FILTER "LinerCommand.*" PROPERTIES LABELS case DISCOVERY_TIMEOUT 60)

# Lifter signals binned by angle and the signature's features (toe, shoulder, peaks, S1-S7).
# The averaged fields on the polar grid and where the pulp is.
add_executable(test_field_average test_field_average.cc)
target_link_libraries(test_field_average PRIVATE tumbler_analysis GTest::gtest_main)
gtest_discover_tests(test_field_average PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(test_signature test_signature.cc)
target_link_libraries(test_signature PRIVATE tumbler_analysis GTest::gtest_main)
gtest_discover_tests(test_signature PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The two-way charge-liner coupling (MPI main: the liner model needs MPI).
add_executable(test_coupled_run test_coupled_run.cc ${PROJECT_SOURCE_DIR}/tests/structure/structure_test_main.cc)
target_link_libraries(test_coupled_run PRIVATE tumbler_app GTest::gtest)
gtest_discover_tests(test_coupled_run PROPERTIES LABELS case DISCOVERY_TIMEOUT 60)

# A very stiff rubber recovers the rigid run: six mill runs, each its own test (one thread each,
# so that `ctest -j` spreads them), then the comparison of their means.
add_executable(test_stiff_rubber test_stiff_rubber.cc ${PROJECT_SOURCE_DIR}/tests/structure/structure_test_main.cc)
target_link_libraries(test_stiff_rubber PRIVATE tumbler_app GTest::gtest)
foreach(realization rigid_0_15 rigid_0_151 rigid_0_152 stiff_rubber_0_15 stiff_rubber_0_151 stiff_rubber_0_152)
  add_test(NAME CoupledRun.StiffRubberRealization.${realization}
           COMMAND test_stiff_rubber --gtest_filter=Realizations/StiffRubberRealization.RunsAndRecordsItsSummary/${realization})
  set_tests_properties(CoupledRun.StiffRubberRealization.${realization} PROPERTIES
                       LABELS case ENVIRONMENT OMP_NUM_THREADS=1 FIXTURES_SETUP stiff_rubber_runs TIMEOUT 1800)
endforeach()
add_test(NAME CoupledRun.VeryStiffRubberRecoversTheRigidRun
         COMMAND test_stiff_rubber --gtest_filter=CoupledRun.VeryStiffRubberRecoversTheRigidRun)
# After tests/signal's SignalCommand.OnACoupledRunsResult, which reads a run before this removes it.
set_tests_properties(CoupledRun.VeryStiffRubberRecoversTheRigidRun PROPERTIES
                     LABELS case FIXTURES_REQUIRED stiff_rubber_runs
                     DEPENDS SignalCommand.OnACoupledRunsResult)

# A ball of the default's largest class on a rubber lifter top of the pilot mill.
add_executable(test_lifter_impact test_lifter_impact.cc ${PROJECT_SOURCE_DIR}/tests/structure/structure_test_main.cc)
target_link_libraries(test_lifter_impact PRIVATE tumbler_app GTest::gtest)
gtest_discover_tests(test_lifter_impact PROPERTIES LABELS case DISCOVERY_TIMEOUT 60)

# The energy ledger of a steady rigid run (the small mill, three revolutions at two steps).
add_executable(test_energy_ledger test_energy_ledger.cc ${PROJECT_SOURCE_DIR}/tests/structure/structure_test_main.cc)
target_link_libraries(test_energy_ledger PRIVATE tumbler_app GTest::gtest)
gtest_discover_tests(test_energy_ledger PROPERTIES LABELS case DISCOVERY_TIMEOUT 60)

# The embedded default with the liner deformable: one revolution (case, one thread so that
# ctest -j spreads it; about 13 minutes on one core of the 2-core machine) and three
# (validation).
add_executable(test_default_deformable test_default_deformable.cc ${PROJECT_SOURCE_DIR}/tests/structure/structure_test_main.cc)
target_link_libraries(test_default_deformable PRIVATE tumbler_app GTest::gtest)
foreach(n 1 3)
  add_test(NAME CoupledRun.DefaultDeformable.${n}_revolutions
           COMMAND test_default_deformable --gtest_filter=Revolutions/DefaultDeformable.RunsToTheEnd/${n}_revolutions)
endforeach()
# COST: ctest -j starts it first, so that the rest of the suite runs beside it.
set_tests_properties(CoupledRun.DefaultDeformable.1_revolutions PROPERTIES
                     LABELS case ENVIRONMENT OMP_NUM_THREADS=1 TIMEOUT 3000 COST 100000)
set_tests_properties(CoupledRun.DefaultDeformable.3_revolutions PROPERTIES
                     LABELS validation TIMEOUT 10800)

# Every listed parameter mutated: a clear error naming it, or accepted by design.
add_executable(test_case_fuzz test_case_fuzz.cc)
target_link_libraries(test_case_fuzz PRIVATE tumbler_case GTest::gtest_main)
gtest_discover_tests(test_case_fuzz PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Ten revolutions of the rigid pilot slice: nothing lost, power, ledger and memory steady.
add_executable(test_long_run test_long_run.cc ${PROJECT_SOURCE_DIR}/tests/structure/structure_test_main.cc)
target_link_libraries(test_long_run PRIVATE tumbler_app GTest::gtest)
gtest_discover_tests(test_long_run PROPERTIES LABELS validation TIMEOUT 10800 DISCOVERY_TIMEOUT 60)
