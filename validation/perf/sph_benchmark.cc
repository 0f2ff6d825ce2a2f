// The slurry's SPH step rate: a cubic tank of triangle walls (floor and four sides), half full of
// fluid at rest in its hydrostatic state, every pass of the step running (binning, the density's
// drift with its diffusion, pressures, the wall particles' state, the accelerations, the fluid's
// force on the walls, the kicks). One JSON line per run, in fluid particle-steps per second.
//   sph_benchmark [--backend cpu|cuda] [--particles N] [--steps S] [--threads T]
//                 [--profile-steps K]
// --profile-steps K: K more steps with the CUDA profiler's capture on (ncu --profile-from-start
// off). A benchmark, never a timed test.

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "benchmark_labels.h"
#include "tumbler/charge/charge_solver.h"
#include "tumbler/charge/sph_fluid.h"

using namespace tumbler;
using charge::real;
using charge::Vec3;

namespace {

void add_quad(charge::SphFluidSetup& s, Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
  const int first = int(s.wall_vertex.size());
  s.wall_vertex.insert(s.wall_vertex.end(), {a, b, c, d});
  s.wall_triangle.insert(s.wall_triangle.end(),
                         {first, first + 1, first + 2, first, first + 2, first + 3});
}

/// A cube of side 1 m with its floor and four sides facing in, half full.
charge::SphFluidSetup half_full_tank(long long particles) {
  charge::SphFluidSetup s;
  const double side = 1.0;
  const int n = std::max(4, int(std::lround(std::cbrt(2.0 * double(particles)))));
  const double dp = side / n;
  s.particle_spacing = dp;
  s.artificial_viscosity = 0.01;
  s.viscosity = 1e-3;
  s.max_flow_speed = 1.0;
  s.domain_min = Vec3{real(-4 * dp), real(-4 * dp), real(-4 * dp)};
  s.domain_max = Vec3{real(side + 4 * dp), real(side + 4 * dp), real(side + 4 * dp)};
  const real l = real(side);
  add_quad(s, Vec3{0, 0, 0}, Vec3{0, 0, l}, Vec3{l, 0, l}, Vec3{l, 0, 0});  // floor, +y
  add_quad(s, Vec3{0, 0, 0}, Vec3{0, l, 0}, Vec3{0, l, l}, Vec3{0, 0, l});  // x = 0, +x
  add_quad(s, Vec3{l, 0, 0}, Vec3{l, 0, l}, Vec3{l, l, l}, Vec3{l, l, 0});  // x = 1, -x
  add_quad(s, Vec3{0, 0, 0}, Vec3{l, 0, 0}, Vec3{l, l, 0}, Vec3{0, l, 0});  // z = 0, +z
  add_quad(s, Vec3{0, 0, l}, Vec3{0, l, l}, Vec3{l, l, l}, Vec3{l, 0, l});  // z = 1, -z
  s.position = charge::sph_fill_box(Vec3{0, 0, 0}, Vec3{l, real(side / 2), l}, dp);
  charge::sph_hydrostatic_column(s, Vec3{0, real(side / 2), 0});
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  std::string backend_name = "cpu";
  long long particles = 100000;
  int steps = 200, threads = 0, profile_steps = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], value = argv[i + 1];
    const double v = std::atof(argv[i + 1]);
    if (a == "--backend" && (value == "cpu" || value == "cuda"))
      backend_name = value;
    else if (a == "--particles" && v >= 64)
      particles = (long long)v;
    else if (a == "--steps" && v >= 1)
      steps = int(v);
    else if (a == "--threads" && v >= 1)
      threads = int(v);
    else if (a == "--profile-steps" && v >= 0)
      profile_steps = int(v);
    else {
      std::fprintf(stderr,
                   "sph_benchmark: bad option %s %s (--backend cpu|cuda, --particles >= 64, "
                   "--steps >= 1, --threads >= 1, --profile-steps >= 0)\n",
                   a.c_str(), value.c_str());
      return 2;
    }
  }
  if (threads > 0)
    omp_set_num_threads(threads);
  const auto backend = backend_name == "cuda" ? execution::Backend::cuda : execution::Backend::cpu;
  const charge::SphFluidSetup setup = half_full_tank(particles);
  const auto t_setup = std::chrono::steady_clock::now();
  auto fluid = charge::make_sph_fluid(setup, backend);
  const double setup_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_setup).count();
  fluid->advance(10);  // first launches and allocations out of the measurement
  (void)fluid->max_speed();
  const auto t0 = std::chrono::steady_clock::now();
  fluid->advance(steps);
  const double speed = fluid->max_speed();  // (waits for the device)
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (profile_steps > 0) {
    charge::set_cuda_profiler_capture(true);
    fluid->advance(profile_steps);
    (void)fluid->max_speed();
    charge::set_cuda_profiler_capture(false);
  }
  const auto& dt = fluid->time_step();
  std::printf(
      "{\"benchmark\":\"sph_tank\",\"build\":\"%s\",\"host\":\"%s\",\"backend\":\"%s\","
      "\"device\":\"%s\",\"precision\":\"%s\",\"threads\":%d,\"fluid_particles\":%d,"
      "\"wall_particles\":%d,\"smoothing_ratio\":%.2f,\"particle_spacing_m\":%.5g,\"steps\":%d,"
      "\"seconds\":%.4f,\"fluid_particle_steps_per_s\":%.4g,\"time_step_s\":%.4g,"
      "\"sound_speed_m_per_s\":%.4g,\"max_speed_m_per_s\":%.3g,\"setup_seconds\":%.2f}\n",
      benchmark::build_label(), benchmark::host_processor().c_str(), backend_name.c_str(),
      backend == execution::Backend::cuda ? charge::cuda_device_name().c_str() : "",
      charge::precision_name, backend == execution::Backend::cuda ? 0 : omp_get_max_threads(),
      fluid->fluid_count(), fluid->wall_particle_count(), setup.smoothing_ratio,
      setup.particle_spacing, steps, seconds, double(fluid->fluid_count()) * steps / seconds,
      dt.chosen, dt.sound_speed, speed, setup_s);
  return 0;
}
