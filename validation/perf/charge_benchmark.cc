// Particle-steps per second of the DEM charge in the pilot-mill case, scaled with N by
// lengthening the periodic slice (same diameter, lifters, filling and size mix, so each
// particle sees the same neighbourhood). Prints one JSON line per run:
//   charge_benchmark [--backend cpu|cuda] [--particles N] [--steps S] [--settle S]
//                    [--max-revolutions R] [--write-liggghts DIR] [--liner outline|hex-surface]
//                    [--exchange-every n] [--threads T1,T2,...] [--profile-steps K]
//                    [--skin-fraction F]
// The rate is that of the mill the user runs: the fill settles at rest (--settle steps), the
// shell turns at full speed, and the charge turns until it is in steady state (SteadyCriterion,
// steady_state.h: over the last four windows of one lifter pitch each, the torque within 6% and
// the contacts per particle within 15%, after at least half a revolution). Only then are the
// --steps measured, the lists rebuilt as needed. A charge not steady within --max-revolutions
// (default 3) is measured all the same but flagged "steady":false, and the program exits with 3.
// --profile-steps K runs K more steps after the measurement with the CUDA profiler's capture on
// (`ncu --profile-from-start off` then profiles those steps of the steady mill alone).
// --skin-fraction F sets the Verlet skin to F times the smallest diameter (Charge/Skin; the
// case's default otherwise), to choose it from the measured cost of list builds against longer
// lists. --threads 1,2 measures the same steady charge with each OpenMP thread count in turn (CPU), one
// line each. The line carries the state the rate belongs to (contacts and pair entries per particle, steps
// per list build, torque): compare two rates only at the same state.
// --liner hex-surface takes the wall from the contact surface of the liner's hex mesh (default
// mesh controls), the wall a coupled run uses; --exchange-every n then does what the coupler does
// to the charge every n steps: new wall vertex positions and velocities in (a vibration of 0.5 mm
// amplitude standing in for the rubber's) and the vertex impulses out, so the rate includes the
// exchange's copies and the list rebuilds a moving wall causes: its cost is the difference from
// the same run without --exchange-every. The structure's own cost is liner_benchmark's.
// --write-liggghts writes the steady, turning charge (DIR/particles.data, LAMMPS/LIGGGHTS
// granular data file with velocities and spins) and the liner at the shell's angle then
// (DIR/liner.stl) so that liggghts_comparison.sh can run LIGGGHTS from the same state with the
// same law, stiffness and step.

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "benchmark_labels.h"
#include "tumbler/charge/steady_state.h"
#include "tumbler/coupling/case/mill_case.h"
#include "tumbler/meshes/hex_mesh_quality.h"
#include "tumbler/meshes/liner_hex_mesh.h"

using namespace tumbler;

namespace {

struct Options {
  std::string backend = "cpu";
  long long particles = 10000;
  int steps = 2000, settle = 2000;
  double max_revolutions = 3;
  std::string liggghts_dir, liner = "outline";
  int exchange_every = 0;
  std::vector<int> threads;  ///< OpenMP thread counts to measure in turn (empty: as set)
  int profile_steps = 0;
  double skin_fraction = 0;  ///< 0: the case's
};

/// Where the turning charge was when it was declared steady (or given up on).
struct TurnedState {
  bool steady = false;
  double revolutions = 0;  ///< turned at full speed before the measurement
  double torque = 0, torque_spread = 0, contacts_per_particle = 0, contact_spread = 0;
};

double contacts_per_particle(const charge::ChargeSolver& solver, double n) {
  return 2.0 * double(solver.contact_counts().particle_pairs) / n;
}

/// Turns the mill one lifter pitch at a time until the charge is steady (at least half a
/// revolution) or `max_revolutions` have passed.
TurnedState turn_until_steady(charge::ChargeSolver& solver,
                              const coupling::cases::MillModel& m,
                              unsigned lifters,
                              double max_revolutions) {
  const double n = double(m.setup.position.size());
  const double pitch = 2 * M_PI / std::max(1u, lifters);
  const int window = std::max(1, int(std::lround(pitch / m.omega / m.setup.time_step)));
  const double start = solver.shell_angle();
  auto turned = [&] { return (solver.shell_angle() - start) / (2 * M_PI); };
  charge::SteadyStateMonitor monitor;
  (void)solver.take_mean_wall_torque();
  TurnedState t;
  while (turned() < max_revolutions) {
    // The contacts averaged over eight instants of the window: one instant's count moves with
    // the collisions under way at that instant.
    double contacts = 0;
    for (int part = 0; part < 8; ++part) {
      solver.advance(window / 8 + (part < window % 8 ? 1 : 0));
      contacts += contacts_per_particle(solver, n) / 8;
    }
    const double torque = solver.take_mean_wall_torque();
    monitor.add(torque, contacts);
    std::fprintf(stderr,
                 "turned %.3f rev: window torque %.1f N m, %.3f contacts per particle (spreads of "
                 "the last %d windows %.3f, %.3f)\n",
                 turned(), torque, contacts, monitor.criterion().windows, monitor.torque_spread(),
                 monitor.contact_spread());
    if (turned() >= 0.5 && monitor.steady()) {
      t.steady = true;
      break;
    }
  }
  t.revolutions = turned();
  t.torque = monitor.mean_torque();
  t.torque_spread = monitor.torque_spread();
  t.contacts_per_particle = monitor.mean_contacts_per_particle();
  t.contact_spread = monitor.contact_spread();
  return t;
}

/// The charge in LIGGGHTS' granular data format (id type diameter density x y z, then the
/// velocities and spins) and the walls at the shell's present angle.
void write_liggghts(const std::string& dir,
                    const charge::ChargeSolver& solver,
                    const coupling::cases::MillCase& c,
                    const coupling::cases::MillModel& m) {
  const charge::ParticleSnapshot p = solver.snapshot();
  const double r = c.profile.liner_radius + c.profile.plate_thickness;
  std::ofstream f(dir + "/particles.data");
  f.precision(17);
  f << "Tumbler steady turning pilot-mill charge\n\n"
    << p.position.size() << " atoms\n2 atom types\n\n"
    << -r << " " << r << " xlo xhi\n"
    << -r << " " << r << " ylo yhi\n0 " << c.slice_length << " zlo zhi\n\nAtoms\n\n";
  for (std::size_t k = 0; k < p.position.size(); ++k)
    f << k + 1 << " 1 " << 2 * p.radius[k] << " "
      << p.mass[k] / (4.0 / 3.0 * M_PI * std::pow(p.radius[k], 3)) << " " << p.position[k].x << " "
      << p.position[k].y << " " << p.position[k].z << "\n";
  f << "\nVelocities\n\n";
  for (std::size_t k = 0; k < p.position.size(); ++k)
    f << k + 1 << " " << p.velocity_now[k].x << " " << p.velocity_now[k].y << " "
      << p.velocity_now[k].z << " " << p.spin_now[k].x << " " << p.spin_now[k].y << " "
      << p.spin_now[k].z << "\n";
  meshes::SurfaceMesh walls = m.walls;
  const double ca = std::cos(solver.shell_angle()), sa = std::sin(solver.shell_angle());
  for (auto& v : walls.vertices)
    v = {ca * v[0] - sa * v[1], sa * v[0] + ca * v[1], v[2]};
  meshes::write_stl_ascii(walls, dir + "/liner.stl");
  std::printf("{\"wrote\":\"%s\",\"dt\":%.10g,\"omega\":%.10g,\"skin\":%.10g}\n", dir.c_str(),
              m.setup.time_step, m.omega, m.setup.skin);
}

/// Times o.steps steps from the present state and prints the JSON line.
void measure(charge::ChargeSolver& solver,
             const Options& o,
             const coupling::cases::MillCase& c,
             const coupling::cases::MillModel& m,
             charge::Backend b,
             const TurnedState& turned) {
  const double n = double(m.setup.position.size());
  const auto before = solver.statistics();
  const double contacts_before = contacts_per_particle(solver, n);
  const std::vector<charge::Vec3> rest = m.setup.wall_vertex;
  std::vector<charge::Vec3> moved = rest, velocity(rest.size(), charge::Vec3{0, 0, 0});
  const auto t0 = std::chrono::steady_clock::now();
  if (o.exchange_every > 0) {
    const double a = 5e-4, w = 2 * M_PI * 200;  // 0.5 mm at 200 Hz, about a lifter's first mode
    for (int done = 0; done < o.steps; done += o.exchange_every) {
      const double t = solver.time();
      for (std::size_t i = 0; i < rest.size(); ++i) {
        const charge::real phase = charge::real(rest[i].x * 40);
        moved[i] = rest[i] + charge::real(a * std::sin(w * t + phase)) * charge::Vec3{1, 0, 0};
        velocity[i] = charge::real(a * w * std::cos(w * t + phase)) * charge::Vec3{1, 0, 0};
      }
      solver.set_wall_vertices(moved, velocity);
      solver.advance(std::min(o.exchange_every, o.steps - done));
      (void)solver.take_vertex_impulse();
    }
  } else {
    solver.advance(o.steps);
  }
  const double torque = solver.take_mean_wall_torque();  // also completes queued GPU work
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto after = solver.statistics();
  const double contacts = 0.5 * (contacts_before + contacts_per_particle(solver, n));
  const long long builds = after.list_builds - before.list_builds;
  const int threads = b == charge::Backend::cpu ? omp_get_max_threads() : 0;
  std::printf(
      "{\"benchmark\":\"charge_mill\",\"build\":\"%s\",\"host\":\"%s\",\"backend\":\"%s\","
      "\"device\":\"%s\",\"precision\":\"%s\","
      "\"threads\":%d,\"particles\":%.0f,\"slice_length_m\":%.4f,\"steps\":%d,\"seconds\":%.4f,"
      "\"particle_steps_per_s\":%.4g,\"particle_steps_per_s_per_thread\":%.4g,"
      "\"steady\":%s,\"revolutions_before\":%.3f,\"contacts_per_particle\":%.3f,"
      "\"pair_entries_per_particle\":%.2f,\"list_builds\":%lld,\"steps_per_list_build\":%.1f,"
      "\"torque_Nm\":%.2f,\"dt\":%.4g,\"skin_m\":%.4g,\"contact_law\":\"%s\","
      "\"liner\":\"%s\",\"wall_triangles\":%zu,\"exchange_every\":%d}\n",
      benchmark::build_label(), benchmark::host_processor().c_str(), o.backend.c_str(),
      b == charge::Backend::cuda ? charge::cuda_device_name().c_str() : "cpu",
      charge::precision_name, threads, n, c.slice_length, o.steps, seconds, n * o.steps / seconds,
      threads ? n * o.steps / seconds / threads : 0.0, turned.steady ? "true" : "false",
      turned.revolutions, contacts, 2.0 * after.particle_list_entries / n, builds,
      builds > 0 ? double(o.steps) / double(builds) : double(o.steps), torque, m.setup.time_step,
      m.setup.skin, "hertz_mindlin", o.liner.c_str(), m.walls.triangle_count(), o.exchange_every);
  std::fflush(stdout);
}

bool parse(int argc, char** argv, Options& o) {
  for (int a = 1; a < argc; a += 2) {
    if (a + 1 >= argc) {
      std::fprintf(stderr, "option %s needs a value\n", argv[a]);
      return false;
    }
    const char* v = argv[a + 1];
    if (!std::strcmp(argv[a], "--backend"))
      o.backend = v;
    else if (!std::strcmp(argv[a], "--particles"))
      o.particles = std::atoll(v);
    else if (!std::strcmp(argv[a], "--steps"))
      o.steps = std::atoi(v);
    else if (!std::strcmp(argv[a], "--settle"))
      o.settle = std::atoi(v);
    else if (!std::strcmp(argv[a], "--max-revolutions"))
      o.max_revolutions = std::atof(v);
    else if (!std::strcmp(argv[a], "--write-liggghts"))
      o.liggghts_dir = v;
    else if (!std::strcmp(argv[a], "--liner"))
      o.liner = v;
    else if (!std::strcmp(argv[a], "--exchange-every"))
      o.exchange_every = std::atoi(v);
    else if (!std::strcmp(argv[a], "--skin-fraction"))
      o.skin_fraction = std::atof(v);
    else if (!std::strcmp(argv[a], "--profile-steps"))
      o.profile_steps = std::atoi(v);
    else if (!std::strcmp(argv[a], "--threads")) {
      for (const char* p = v; *p;) {
        char* end = nullptr;
        const long t = std::strtol(p, &end, 10);
        if (end == p || t < 1) {
          std::fprintf(stderr, "--threads takes counts >= 1 separated by commas, not %s\n", v);
          return false;
        }
        o.threads.push_back(int(t));
        p = *end == ',' ? end + 1 : end;
      }
    } else {
      std::fprintf(stderr, "unknown option %s\n", argv[a]);
      return false;
    }
  }
  if (o.backend != "cpu" && o.backend != "cuda") {
    std::fprintf(stderr, "--backend must be cpu or cuda, not %s\n", o.backend.c_str());
    return false;
  }
  if (o.liner != "outline" && o.liner != "hex-surface") {
    std::fprintf(stderr, "--liner must be outline or hex-surface, not %s\n", o.liner.c_str());
    return false;
  }
  if (o.particles < 1 || o.steps < 1 || o.settle < 0 || !(o.max_revolutions > 0.5) ||
      o.exchange_every < 0 || o.profile_steps < 0 || o.skin_fraction < 0) {
    std::fprintf(stderr,
                 "--particles and --steps must be >= 1, --settle, --exchange-every and "
                 "--profile-steps >= 0, --skin-fraction > 0, "
                 "--max-revolutions > 0.5\n");
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, o))
    return 2;
  coupling::cases::MillCase c = coupling::cases::pilot_mill_case();
  if (o.skin_fraction > 0)
    c.skin_fraction = o.skin_fraction;
  // Particles per metre of slice from the default case, then the length for N.
  const coupling::cases::MillModel base = coupling::cases::build_mill_model(c);
  const double per_metre = double(base.setup.position.size()) / c.slice_length;
  c.slice_length = std::max(0.1, o.particles / per_metre);
  c.axial_segment_length = c.slice_length;
  meshes::SurfaceMesh hex_surface;
  if (o.liner == "hex-surface") {
    meshes::HexMeshControls controls;
    controls.z0 = 0;
    controls.z1 = c.slice_length;
    hex_surface = meshes::boundary_surface(meshes::make_liner_hex_mesh(c.profile, controls),
                                           meshes::LinerBoundary::contact_surface);
  }
  coupling::cases::MillModel m =
      coupling::cases::build_mill_model(c, o.liner == "hex-surface" ? &hex_surface : nullptr);
  m.setup.record_vertex_impulse = o.exchange_every > 0;
  const charge::Backend b = o.backend == "cuda" ? charge::Backend::cuda : charge::Backend::cpu;
  auto solver = charge::make_charge_solver(m.setup, b);
  solver->advance(o.settle);
  solver->set_shell_omega(m.omega);
  const TurnedState turned =
      turn_until_steady(*solver, m, c.profile.lifter_count, o.max_revolutions);
  if (!turned.steady)
    std::fprintf(stderr,
                 "not steady after %.2f revolutions (torque spread %.3f, contact spread %.3f): the "
                 "rate is flagged\n",
                 turned.revolutions, turned.torque_spread, turned.contact_spread);
  if (!o.liggghts_dir.empty())
    write_liggghts(o.liggghts_dir, *solver, c, m);

  if (o.threads.empty())
    o.threads.push_back(omp_get_max_threads());
  for (int t : o.threads) {
    omp_set_num_threads(t);
    measure(*solver, o, c, m, b, turned);
  }
  if (o.profile_steps > 0) {
    charge::set_cuda_profiler_capture(true);
    solver->advance(o.profile_steps);
    (void)solver->take_mean_wall_torque();  // completes the captured work
    charge::set_cuda_profiler_capture(false);
  }
  return turned.steady ? 0 : 3;
}
