// Explicit-step throughput of the rubber liner: the internal force by Tumbler's cell loop and by
// deal.II's matrix-free operator, and whole central-difference steps by the deal.II model and (one
// rank) by the explicit liner without deal.II, as DoF-steps per second
// (per core: per rank and thread; the cell loop takes OMP_NUM_THREADS threads, deal.II's matrix-free
// operator one). One JSON line per measurement on stdout.
//
//   liner_benchmark [--length 0.1] [--profile-size 0.015] [--thickness-size 0.015]
//                   [--axial-size 0.0125] [--repetitions 50] [--machine NAME]
//   mpirun -np 2 liner_benchmark ...   (rates are then per rank)

#include <deal.II/base/mpi.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "benchmark_labels.h"
#include "tumbler/meshes/liner_hex_mesh.h"
#include "tumbler/structure/explicit/explicit_liner.h"
#include "tumbler/structure/liner_model.h"

using namespace tumbler;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  meshes::HexMeshControls c;
  c.z1 = 0.1;
  unsigned repetitions = 50;
  std::string machine = benchmark::host_processor();
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    const double v = std::atof(argv[i + 1]);
    if (a == "--length")
      c.z1 = v;
    else if (a == "--profile-size")
      c.profile_element_size = v;
    else if (a == "--thickness-size")
      c.thickness_element_size = v;
    else if (a == "--axial-size")
      c.axial_element_size = v;
    else if (a == "--repetitions")
      repetitions = unsigned(v);
    else if (a == "--machine")
      machine = argv[i + 1];
    else {
      std::fprintf(stderr, "liner_benchmark: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  const meshes::HexMesh mesh = meshes::make_liner_hex_mesh(meshes::LinerProfile{}, c);
  structure::StructureOptions o;
  structure::LinerModel model(
      mesh, {structure::mat007_rubber(1.5e6), structure::mat007_rubber(1.5e6), structure::steel()},
      o, MPI_COMM_WORLD);
  // A smooth deformation of a few millimetres, so the law works on a general F.
  model.set_displacement([](const structure::Vector3& X) {
    return structure::Vector3{2e-3 * std::sin(9 * X[1]), -2e-3 * std::cos(7 * X[0]),
                              1e-4 * std::sin(30 * X[2])};
  });
  const unsigned ranks = model.rank_count();
  const bool root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  const double dofs = double(model.dof_count());
  // The cell loop's threads; deal.II's matrix-free operator runs on one. Each measure is per core
  // of the threads it ran on.
  const int cell_loop_threads = omp_get_max_threads();
  auto report = [&](const char* what, double seconds, unsigned reps, int threads) {
    const double rate = dofs * reps / seconds;
    if (root)
      std::printf(
          "{\"benchmark\": \"liner_explicit\", \"build\": \"%s\", \"machine\": \"%s\", "
          "\"measure\": \"%s\", \"cells\": %llu, "
          "\"dofs\": %.0f, \"length_m\": %g, \"ranks\": %u, \"threads\": %d, \"repetitions\": %u, "
          "\"seconds\": %.4f, \"dof_steps_per_s\": %.4e, \"dof_steps_per_s_per_core\": %.4e}\n",
          benchmark::build_label(), machine.c_str(), what,
          static_cast<unsigned long long>(model.cell_count()), dofs, c.z1, ranks, threads, reps,
          seconds, rate, rate / (ranks * threads));
  };
  for (auto method :
       {structure::InternalForceMethod::cell_loop, structure::InternalForceMethod::matrix_free}) {
    model.evaluate_internal_force(method, 2);  // warm up
    MPI_Barrier(MPI_COMM_WORLD);
    const auto t0 = std::chrono::steady_clock::now();
    model.evaluate_internal_force(method, repetitions);
    MPI_Barrier(MPI_COMM_WORLD);
    const bool cell_loop = method == structure::InternalForceMethod::cell_loop;
    report(cell_loop ? "internal force, cell loop" : "internal force, matrix-free",
           seconds_since(t0), repetitions, cell_loop ? cell_loop_threads : 1);
  }
  // The steps start from rest on the undeformed liner (the deformation above is no equilibrium:
  // stepping from it inverts cells within about 50 steps) and turn with gravity.
  model.set_displacement([](const structure::Vector3&) {
    return structure::Vector3{0.0, 0.0, 0.0};
  });
  model.set_frame(structure::FrameState{0.0, 2.7, 0.0, {0.0, -9.81, 0.0}});
  model.set_time_step(0.9 * model.critical_time_step());
  MPI_Barrier(MPI_COMM_WORLD);
  auto t0 = std::chrono::steady_clock::now();
  for (unsigned s = 0; s < repetitions; ++s)
    model.step();
  MPI_Barrier(MPI_COMM_WORLD);
  report("central-difference step (cell loop)", seconds_since(t0), repetitions, cell_loop_threads);
  if (ranks > 1)
    return 0;
  // The same steps by the explicit liner without deal.II (structure/explicit, CPU backend), in the
  // same call: the explicit loop's two homes compared on one machine.
  structure::ExplicitLiner liner(
      mesh, {structure::mat007_rubber(1.5e6), structure::mat007_rubber(1.5e6), structure::steel()},
      o);
  liner.set_displacement([](const structure::Vector3& X) {
    return structure::Vector3{2e-3 * std::sin(9 * X[1]), -2e-3 * std::cos(7 * X[0]),
                              1e-4 * std::sin(30 * X[2])};
  });
  liner.evaluate_internal_force(2);
  t0 = std::chrono::steady_clock::now();
  liner.evaluate_internal_force(repetitions);
  report("internal force (explicit liner, cpu)", seconds_since(t0), repetitions, cell_loop_threads);
  liner.set_displacement([](const structure::Vector3&) { return structure::Vector3{0, 0, 0}; });
  liner.set_frame(structure::FrameState{0.0, 2.7, 0.0, {0.0, -9.81, 0.0}});
  liner.set_time_step(0.9 * liner.critical_time_step());
  t0 = std::chrono::steady_clock::now();
  for (unsigned s = 0; s < repetitions; ++s)
    liner.step();
  report("central-difference step (explicit liner, cpu)", seconds_since(t0), repetitions,
         cell_loop_threads);
  return 0;
}
