// Particle-steps per second of the DEM charge in the pilot-mill case, scaled with N by
// lengthening the periodic slice (same diameter, lifters, filling and size mix, so each
// particle sees the same neighbourhood). Prints one JSON line per run:
//   charge_benchmark [--backend cpu|cuda] [--particles N] [--steps S] [--settle S]
//                    [--write-liggghts DIR] [--liner outline|hex-surface] [--exchange-every n]
// --liner hex-surface takes the wall from the contact surface of the liner's hex mesh (default
// mesh controls), the wall a coupled run uses; --exchange-every n then does what the coupler does
// to the charge every n steps: new wall vertex positions and velocities in (a vibration of 0.5 mm
// amplitude standing in for the rubber's) and the vertex impulses out, so the rate includes the
// exchange's copies and the list rebuilds a moving wall causes: its cost is the difference from
// the same run without --exchange-every. The structure's own cost is liner_benchmark's.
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

#include "benchmark_labels.h"
#include "tumbler/coupling/case/mill_case.h"
#include "tumbler/meshes/hex_mesh_quality.h"
#include "tumbler/meshes/liner_hex_mesh.h"

using namespace tumbler;

int main(int argc, char** argv) {
  std::string backend = "cpu";
  long long particles = 10000;
  int steps = 2000, settle = 2000;
  std::string liggghts_dir, liner = "outline";
  int exchange_every = 0;
  for (int a = 1; a + 1 < argc; a += 2) {
    if (!std::strcmp(argv[a], "--backend"))
      backend = argv[a + 1];
    else if (!std::strcmp(argv[a], "--particles"))
      particles = std::atoll(argv[a + 1]);
    else if (!std::strcmp(argv[a], "--steps"))
      steps = std::atoi(argv[a + 1]);
    else if (!std::strcmp(argv[a], "--settle"))
      settle = std::atoi(argv[a + 1]);
    else if (!std::strcmp(argv[a], "--write-liggghts"))
      liggghts_dir = argv[a + 1];
    else if (!std::strcmp(argv[a], "--liner"))
      liner = argv[a + 1];
    else if (!std::strcmp(argv[a], "--exchange-every"))
      exchange_every = std::atoi(argv[a + 1]);
    else {
      std::fprintf(stderr, "unknown option %s\n", argv[a]);
      return 2;
    }
  }
  coupling::cases::MillCase c = coupling::cases::pilot_mill_case();
  // Particles per metre of slice from the default case, then the length for N.
  const coupling::cases::MillModel base = coupling::cases::build_mill_model(c);
  const double per_metre = double(base.setup.position.size()) / c.slice_length;
  c.slice_length = std::max(0.1, particles / per_metre);
  c.axial_segment_length = c.slice_length;
  meshes::SurfaceMesh hex_surface;
  if (liner == "hex-surface") {
    meshes::HexMeshControls controls;
    controls.z0 = 0;
    controls.z1 = c.slice_length;
    hex_surface = meshes::boundary_surface(meshes::make_liner_hex_mesh(c.profile, controls),
                                           meshes::LinerBoundary::contact_surface);
  } else if (liner != "outline") {
    std::fprintf(stderr, "--liner must be outline or hex-surface\n");
    return 2;
  }
  coupling::cases::MillModel m =
      coupling::cases::build_mill_model(c, liner == "hex-surface" ? &hex_surface : nullptr);
  m.setup.record_vertex_impulse = exchange_every > 0;
  const charge::Backend b = backend == "cuda" ? charge::Backend::cuda : charge::Backend::cpu;
  auto solver = charge::make_charge_solver(m.setup, b);
  solver->advance(settle);
  if (!liggghts_dir.empty()) {
    // The settled state in LIGGGHTS' granular data format: id type diameter density x y z.
    const charge::ParticleSnapshot p = solver->snapshot();
    const double r = c.profile.liner_radius + c.profile.plate_thickness;
    std::ofstream f(liggghts_dir + "/particles.data");
    f.precision(17);
    f << "Tumbler settled pilot-mill charge\n\n"
      << p.position.size() << " atoms\n2 atom types\n\n"
      << -r << " " << r << " xlo xhi\n"
      << -r << " " << r << " ylo yhi\n0 " << c.slice_length << " zlo zhi\n\nAtoms\n\n";
    for (std::size_t k = 0; k < p.position.size(); ++k)
      f << k + 1 << " 1 " << 2 * p.radius[k] << " "
        << p.mass[k] / (4.0 / 3.0 * M_PI * std::pow(p.radius[k], 3)) << " " << p.position[k].x
        << " " << p.position[k].y << " " << p.position[k].z << "\n";
    meshes::write_stl_ascii(m.walls, liggghts_dir + "/liner.stl");
    std::printf("{\"wrote\":\"%s\",\"dt\":%.10g,\"omega\":%.10g,\"skin\":%.10g}\n",
                liggghts_dir.c_str(), m.setup.time_step, m.omega, m.setup.skin);
  }
  solver->set_shell_omega(m.omega);
  solver->advance(200);
  const auto before = solver->statistics();
  const std::vector<charge::Vec3> rest = m.setup.wall_vertex;
  std::vector<charge::Vec3> moved = rest, velocity(rest.size(), charge::Vec3{0, 0, 0});
  const auto t0 = std::chrono::steady_clock::now();
  if (exchange_every > 0) {
    const double a = 5e-4, w = 2 * M_PI * 200;  // 0.5 mm at 200 Hz, about a lifter's first mode
    for (int done = 0; done < steps; done += exchange_every) {
      const double t = solver->time();
      for (std::size_t i = 0; i < rest.size(); ++i) {
        const charge::real phase = charge::real(rest[i].x * 40);
        moved[i] = rest[i] + charge::real(a * std::sin(w * t + phase)) * charge::Vec3{1, 0, 0};
        velocity[i] = charge::real(a * w * std::cos(w * t + phase)) * charge::Vec3{1, 0, 0};
      }
      solver->set_wall_vertices(moved, velocity);
      solver->advance(std::min(exchange_every, steps - done));
      (void)solver->take_vertex_impulse();
    }
  } else {
    solver->advance(steps);
  }
  (void)solver->take_mean_wall_torque();  // forces completion of queued GPU work
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto after = solver->statistics();
  const double n = double(m.setup.position.size());
  const int threads = b == charge::Backend::cpu ? omp_get_max_threads() : 0;
  std::printf(
      "{\"benchmark\":\"charge_mill\",\"build\":\"%s\",\"host\":\"%s\",\"backend\":\"%s\","
      "\"device\":\"%s\",\"precision\":\"%s\","
      "\"threads\":%d,\"particles\":%.0f,\"slice_length_m\":%.4f,\"steps\":%d,\"seconds\":%.4f,"
      "\"particle_steps_per_s\":%.4g,\"particle_steps_per_s_per_thread\":%.4g,"
      "\"list_builds\":%lld,\"pair_entries_per_particle\":%.2f,\"dt\":%.4g,\"contact_law\":\"%s\","
      "\"liner\":\"%s\",\"wall_triangles\":%zu,\"exchange_every\":%d}\n",
      benchmark::build_label(), benchmark::host_processor().c_str(), backend.c_str(),
      b == charge::Backend::cuda ? charge::cuda_device_name().c_str() : "cpu",
      charge::precision_name, threads, n, c.slice_length, steps, seconds, n * steps / seconds,
      threads ? n * steps / seconds / threads : 0.0,
      (long long)(after.list_builds - before.list_builds), after.particle_list_entries / n,
      m.setup.time_step, "hertz_mindlin", liner.c_str(), m.walls.triangle_count(), exchange_every);
  return 0;
}
