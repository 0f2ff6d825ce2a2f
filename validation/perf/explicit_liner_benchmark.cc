// Explicit-step throughput of the liner without deal.II (structure/explicit), on the CPU (OpenMP,
// the cells in SIMD lanes) or a CUDA device: the internal force alone and whole central-difference
// steps, as DoF-steps per second. The pilot slice by default; --length 1.22 is the full-length
// pilot mill. One JSON line per measurement on stdout.
//
//   explicit_liner_benchmark [--backend cpu|cuda] [--length 0.1] [--profile-size 0.015]
//                            [--thickness-size 0.015] [--axial-size 0.0125] [--steps 200]
//                            [--shell rigid|ring] [--inversion-check-steps K]
//                            [--profile-steps K] [--machine NAME]
// --shell ring: the bolted face on the steel ring (Shell/Model = ring, its defaults); the steps'
// line then gives the ring's part of a step (its host code and the copies to and from it).
// --inversion-check-steps K: steps between two reads of the inverted-cell verdict
// (ExplicitLiner::set_inversion_check_steps; the backend's default otherwise).
// --profile-steps K: after the measurements, K more steps with the CUDA profiler's capture on
// (for `ncu --profile-from-start off`: the capture sees whole steps and nothing else).

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "benchmark_labels.h"
#include "tumbler/charge/charge_solver.h"
#include "tumbler/meshes/liner_hex_mesh.h"
#include "tumbler/structure/explicit/explicit_liner.h"

using namespace tumbler;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  meshes::HexMeshControls c;
  c.z1 = 0.1;
  unsigned steps = 200, profile_steps = 0;
  execution::Backend backend = execution::Backend::cpu;
  std::string machine;
  bool ring = false;
  unsigned check_steps = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], value = argv[i + 1];
    const double v = std::atof(argv[i + 1]);
    if (a == "--backend" && (value == "cpu" || value == "cuda"))
      backend = value == "cpu" ? execution::Backend::cpu : execution::Backend::cuda;
    else if (a == "--length" && v > 0)
      c.z1 = v;
    else if (a == "--profile-size" && v > 0)
      c.profile_element_size = v;
    else if (a == "--thickness-size" && v > 0)
      c.thickness_element_size = v;
    else if (a == "--axial-size" && v > 0)
      c.axial_element_size = v;
    else if (a == "--steps" && v >= 1)
      steps = unsigned(v);
    else if (a == "--profile-steps" && v >= 0)
      profile_steps = unsigned(v);
    else if (a == "--machine")
      machine = value;
    else if (a == "--shell" && (value == "rigid" || value == "ring"))
      ring = value == "ring";
    else if (a == "--inversion-check-steps" && v >= 1)
      check_steps = unsigned(v);
    else {
      std::fprintf(stderr,
                   "explicit_liner_benchmark: bad option %s %s (--backend cpu|cuda, --length, "
                   "--profile-size, --thickness-size, --axial-size [m] > 0, --steps >= 1, "
                   "--profile-steps >= 0, --shell rigid|ring, --inversion-check-steps >= 1, "
                   "--machine NAME)\n",
                   a.c_str(), value.c_str());
      return 2;
    }
  }
  const bool gpu = backend == execution::Backend::cuda;
  if (machine.empty())
    machine = gpu ? charge::cuda_device_name() : benchmark::host_processor();
  const meshes::HexMesh mesh = meshes::make_liner_hex_mesh(meshes::LinerProfile{}, c);
  structure::StructureOptions o;
  if (ring)
    o.shell.model = structure::ShellModel::ring;
  structure::ExplicitLiner liner(
      mesh, {structure::mat007_rubber(1.5e6), structure::mat007_rubber(1.5e6), structure::steel()},
      o, backend);
  if (check_steps > 0)
    liner.set_inversion_check_steps(check_steps);
  const double dofs = double(liner.dof_count());
  const int threads = gpu ? 0 : omp_get_max_threads();
  auto report = [&](const char* what, double seconds, unsigned reps, double shell_seconds) {
    const double rate = dofs * reps / seconds;
    std::printf(
        "{\"benchmark\": \"explicit_liner\", \"build\": \"%s\", \"machine\": \"%s\", "
        "\"backend\": \"%s\", \"measure\": \"%s\", \"shell\": \"%s\", \"cells\": %llu, "
        "\"dofs\": %.0f, \"length_m\": %g, \"threads\": %d, \"repetitions\": %u, "
        "\"seconds\": %.4f, \"seconds_per_step\": %.4e, \"dof_steps_per_s\": %.4e, "
        "\"shell_seconds_per_step\": %.4e, \"inversion_check_steps\": %u}\n",
        benchmark::build_label(), machine.c_str(), gpu ? "cuda" : "cpu", what,
        ring ? "ring" : "rigid", static_cast<unsigned long long>(liner.cell_count()), dofs, c.z1,
        threads, reps, seconds, seconds / reps, rate, shell_seconds / reps, check_steps);
    std::fflush(stdout);
  };
  // A smooth deformation of a few millimetres, so the law works on a general F.
  liner.set_displacement([](const structure::Vector3& X) {
    return structure::Vector3{2e-3 * std::sin(9 * X[1]), -2e-3 * std::cos(7 * X[0]),
                              1e-4 * std::sin(30 * X[2])};
  });
  liner.evaluate_internal_force(3);  // warm up (and the device's first launches)
  auto t0 = std::chrono::steady_clock::now();
  liner.evaluate_internal_force(steps);
  report("internal force", seconds_since(t0), steps, 0.0);
  // The steps start from rest on the undeformed liner (the deformation above is no equilibrium)
  // and turn with gravity, with forces on the contact surface.
  liner.set_displacement([](const structure::Vector3&) { return structure::Vector3{0, 0, 0}; });
  liner.set_velocity([](const structure::Vector3&) { return structure::Vector3{0, 0, 0}; });
  liner.set_frame(structure::FrameState{0.0, 2.7, 0.0, {0.0, -9.81, 0.0}});
  std::vector<double> forces(3 * liner.contact_surface().vertex_count(), 0.0);
  for (std::size_t i = 0; i < liner.contact_surface().vertex_count(); ++i)
    forces[3 * i + 1] = -0.5 * std::sin(40 * liner.contact_surface().reference_position[i][0]);
  liner.set_surface_forces(forces);
  liner.set_time_step(0.9 * liner.critical_time_step());
  liner.step();
  const double shell_before = liner.shell_seconds();
  t0 = std::chrono::steady_clock::now();
  for (unsigned s = 0; s < steps; ++s)
    liner.step();
  report("central-difference step", seconds_since(t0), steps, liner.shell_seconds() - shell_before);
  if (profile_steps > 0) {
    charge::set_cuda_profiler_capture(true);
    for (unsigned s = 0; s < profile_steps; ++s)
      liner.step();
    charge::set_cuda_profiler_capture(false);
  }
  return 0;
}
