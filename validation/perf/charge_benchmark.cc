// Particle-steps per second of the DEM charge in the pilot-mill case, scaled with N by
// lengthening the periodic slice (same diameter, lifters, filling and size mix, so each
// particle sees the same neighbourhood). Prints one JSON line per run:
//   charge_benchmark [--backend cpu|cuda] [--particles N] [--steps S] [--settle S]
//                    [--write-liggghts DIR]
// --write-liggghts writes the settled charge (DIR/particles.data, LAMMPS/LIGGGHTS granular
// data file) and the liner (DIR/liner.stl) so that liggghts_comparison.sh can run LIGGGHTS
// from the same state with the same law, stiffness and step.
// The rate is measured while the mill turns at full speed, lists rebuilt as needed.

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "tumbler/coupling/mill_case.h"

using namespace tumbler;

int main(int argc, char** argv) {
  std::string backend = "cpu";
  long long particles = 10000;
  int steps = 2000, settle = 2000;
  std::string liggghts_dir;
  for (int a = 1; a + 1 < argc; a += 2) {
    if (!std::strcmp(argv[a], "--backend")) backend = argv[a + 1];
    else if (!std::strcmp(argv[a], "--particles")) particles = std::atoll(argv[a + 1]);
    else if (!std::strcmp(argv[a], "--steps")) steps = std::atoi(argv[a + 1]);
    else if (!std::strcmp(argv[a], "--settle")) settle = std::atoi(argv[a + 1]);
    else if (!std::strcmp(argv[a], "--write-liggghts")) liggghts_dir = argv[a + 1];
    else {
      std::fprintf(stderr, "unknown option %s\n", argv[a]);
      return 2;
    }
  }
  coupling::MillCase c = coupling::pilot_mill_case();
  // Particles per metre of slice from the default case, then the length for N.
  const coupling::MillModel base = coupling::build_mill_model(c);
  const double per_metre = double(base.setup.position.size()) / c.slice_length;
  c.slice_length = std::max(0.1, particles / per_metre);
  c.axial_segment_length = c.slice_length;
  const coupling::MillModel m = coupling::build_mill_model(c);
  const charge::Backend b = backend == "cuda" ? charge::Backend::cuda : charge::Backend::cpu;
  auto solver = charge::make_charge_solver(m.setup, b);
  solver->advance(settle);
  if (!liggghts_dir.empty()) {
    // The settled state in LIGGGHTS' granular data format: id type diameter density x y z.
    const charge::ParticleSnapshot p = solver->snapshot();
    const double r = c.profile.liner_radius + c.profile.plate_thickness;
    std::ofstream f(liggghts_dir + "/particles.data");
    f.precision(17);
    f << "Tumbler settled pilot-mill charge\n\n" << p.position.size() << " atoms\n2 atom types\n\n"
      << -r << " " << r << " xlo xhi\n" << -r << " " << r << " ylo yhi\n0 " << c.slice_length
      << " zlo zhi\n\nAtoms\n\n";
    for (std::size_t k = 0; k < p.position.size(); ++k)
      f << k + 1 << " 1 " << 2 * p.radius[k] << " " << p.mass[k] / (4.0 / 3.0 * M_PI * std::pow(p.radius[k], 3))
        << " " << p.position[k].x << " " << p.position[k].y << " " << p.position[k].z << "\n";
    meshes::write_stl_ascii(m.walls, liggghts_dir + "/liner.stl");
    std::printf("{\"wrote\":\"%s\",\"dt\":%.10g,\"omega\":%.10g,\"skin\":%.10g}\n",
                liggghts_dir.c_str(), m.setup.time_step, m.omega, m.setup.skin);
  }
  solver->set_shell_omega(m.omega);
  solver->advance(200);
  const auto before = solver->statistics();
  const auto t0 = std::chrono::steady_clock::now();
  solver->advance(steps);
  (void)solver->take_mean_wall_torque();  // forces completion of queued GPU work
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto after = solver->statistics();
  const double n = double(m.setup.position.size());
  const int threads = b == charge::Backend::cpu ? omp_get_max_threads() : 0;
  std::printf(
      "{\"benchmark\":\"charge_mill\",\"backend\":\"%s\",\"device\":\"%s\",\"precision\":\"%s\","
      "\"threads\":%d,\"particles\":%.0f,\"slice_length_m\":%.4f,\"steps\":%d,\"seconds\":%.4f,"
      "\"particle_steps_per_s\":%.4g,\"particle_steps_per_s_per_thread\":%.4g,"
      "\"list_builds\":%lld,\"pair_entries_per_particle\":%.2f,\"dt\":%.4g,\"contact_law\":\"%s\"}\n",
      backend.c_str(), b == charge::Backend::cuda ? charge::cuda_device_name().c_str() : "cpu",
      charge::precision_name, threads, n, c.slice_length, steps, seconds, n * steps / seconds,
      threads ? n * steps / seconds / threads : 0.0,
      (long long)(after.list_builds - before.list_builds), after.particle_list_entries / n,
      m.setup.time_step, "hertz_mindlin");
  return 0;
}
