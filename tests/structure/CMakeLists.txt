# Tests of the liner's structure model. The material laws and the explicit liner need no deal.II
# (they build in the lean configuration too); the finite-element model's tests do.
include(GoogleTest)
add_executable(test_structure_material
  test_material.cc
  test_explicit_stability.cc
  test_hex_point_kernel.cc
)
target_link_libraries(test_structure_material PRIVATE tumbler_structure_material GTest::gtest_main)
gtest_discover_tests(test_structure_material PROPERTIES LABELS unit)

# The explicit liner's backends: thread counts, errors, and CUDA against the CPU (label gpu).
add_executable(test_explicit_liner_backends test_explicit_liner_backends.cc)
target_link_libraries(test_explicit_liner_backends PRIVATE tumbler_structure_explicit GTest::gtest_main
                      OpenMP::OpenMP_CXX)
gtest_discover_tests(test_explicit_liner_backends TEST_FILTER "-*Gpu*" PROPERTIES LABELS unit
                     DISCOVERY_TIMEOUT 60)
gtest_discover_tests(test_explicit_liner_backends TEST_FILTER "*Gpu*" TEST_SUFFIX .gpu
                     PROPERTIES LABELS gpu DISCOVERY_TIMEOUT 60)

# The steel shell: the ring against closed forms, and tied to the rubber.
add_executable(test_ring_shell test_ring_shell.cc)
target_link_libraries(test_ring_shell PRIVATE tumbler_structure_explicit tumbler_structure_shell
                      GTest::gtest_main)
gtest_discover_tests(test_ring_shell PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

if(TUMBLER_LEAN)
  return()
endif()

# The finite-element model (deal.II, MPI).
add_executable(test_liner_model
  structure_test_main.cc
  test_liner_model.cc
)
target_link_libraries(test_liner_model PRIVATE tumbler_structure GTest::gtest)
gtest_discover_tests(test_liner_model PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# One rank against two: the liner on a parallel::distributed triangulation.
add_executable(test_structure_mpi
  structure_test_main.cc
  test_structure_mpi.cc
)
target_link_libraries(test_structure_mpi PRIVATE tumbler_structure GTest::gtest)
find_package(MPI REQUIRED COMPONENTS C)
add_test(NAME structure.distributed_two_ranks
         COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe
                 $<TARGET_FILE:test_structure_mpi>)
# OpenMPI refuses to start as root unless told (CI containers run as root). One thread per rank:
# two ranks on two cores already fill the machine.
set_tests_properties(structure.distributed_two_ranks PROPERTIES LABELS unit TIMEOUT 300
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;OMP_NUM_THREADS=1")

# The lifter cantilever against the linear-elastic reference, with refinement (about a minute).
add_executable(test_liner_convergence
  structure_test_main.cc
  test_liner_convergence.cc
)
target_link_libraries(test_liner_convergence PRIVATE tumbler_structure GTest::gtest)
gtest_discover_tests(test_liner_convergence PROPERTIES LABELS case TIMEOUT 600 DISCOVERY_TIMEOUT 60)

# The explicit liner against the deal.II model's explicit step.
add_executable(test_explicit_liner
  structure_test_main.cc
  test_explicit_liner.cc
)
target_link_libraries(test_explicit_liner PRIVATE tumbler_structure tumbler_structure_explicit GTest::gtest)
gtest_discover_tests(test_explicit_liner PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
