#include "tumbler/coupling/mill_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <fmt/core.h>

#include <mpi.h>

#include "tumbler/coupling/case_error.h"
#include "tumbler/coupling/charge_containment.h"
#include "tumbler/coupling/energy_ledger.h"
#include "tumbler/coupling/liner_coupler.h"
#include "tumbler/coupling/charge_field_average.h"
#include "tumbler/coupling/result_file.h"
#include "tumbler/coupling/vtk_output.h"
#include "tumbler/charge/step_view.h"

#ifndef TUMBLER_PLOT_SCRIPT
#define TUMBLER_PLOT_SCRIPT ""
#endif
#ifndef TUMBLER_VERSION
#define TUMBLER_VERSION "0"
#endif

namespace tumbler::coupling {
namespace {

namespace fs = std::filesystem;

/// A CaseError of the model as the case file's error: file, line, parameter, message.
CaseInputError case_input_error(const Case& c, const CaseError& e) {
  const int line = find_parameter_line(c.text, e.parameter());
  return CaseInputError(c.source + (line ? ":" + std::to_string(line) : std::string()) + ": " + e.parameter() +
                        ": " + e.what());
}

int mpi_rank_count() {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

/// Progress on one terminal line: revolutions, simulated time, rate, time left.
void draw_progress(double done_fraction, double revolutions, double t, double rate, double left_s) {
  const int width = 30;
  const int filled = int(done_fraction * width);
  std::fprintf(stderr, "\r[%s%s] %5.1f%%  rev %5.2f  t %7.3f s  %.3g particle-steps/s  left %4.0f s ",
               std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
               100 * done_fraction, revolutions, t, rate, left_s);
  std::fflush(stderr);
}

std::string pair_name(const std::vector<std::string>& names, int a, int b) {
  auto label = [](const std::string& n) { return n == "steel" ? std::string("ball") : n; };
  return label(names[a]) + "-" + label(names[b]);
}

}  // namespace

RunSummary run_mill(const Case& c, bool progress) {
  // The liner: the deformable model, or its contact surface as a rigid wall. Both checked
  // before any file is written.
  std::unique_ptr<LinerCoupler> coupler;
  meshes::SurfaceMesh liner_wall;
  if (c.coupling.deformable && mpi_rank_count() > 1)
    throw CaseInputError(c.source + ": Coupling/Liner: a coupled run uses one MPI rank (the charge is not "
                                    "distributed); run it without mpirun");
  MillModel m;
  try {
    if (c.coupling.deformable) {
      coupler = std::make_unique<LinerCoupler>(c);
      liner_wall = coupler->charge_wall();
    } else {
      liner_wall = rigid_liner_wall(c);
    }
    m = build_mill_model(c.mill, &liner_wall);
    if (coupler) coupler->choose_exchange(m);
  } catch (const CaseError& e) {
    throw case_input_error(c, e);
  }
  m.setup.useful_impact_energy = c.run.useful_impact_energy;
  m.setup.record_vertex_impulse = bool(coupler);
  m.setup.record_wall_wear = bool(coupler);
  m.setup.wear_impact_speed = c.coupling.wear.impact_speed_threshold;
  m.setup.wear_peak_impact_angle_deg = c.coupling.wear.peak_impact_angle_deg;
  charge::Backend backend = charge::Backend::cpu;
  if (c.run.backend == "cuda" || (c.run.backend == "auto" && charge::cuda_device_available()))
    backend = charge::Backend::cuda;

  const double dt = m.setup.time_step;
  const double R = c.mill.profile.liner_radius;
  const std::size_t n = m.setup.position.size();
  std::printf("Tumbler %s: %s\n", TUMBLER_VERSION, c.source.c_str());
  std::printf("  mill: D = %.3f m, slice %.3f m of %.3f m, %u lifters, J = %.2f, %.0f%% of critical "
              "(N_c = %.2f rpm, %.2f rpm, omega = %.3f rad/s)\n",
              2 * R, c.mill.slice_length, c.mill.full_length, c.mill.profile.lifter_count,
              c.mill.filling, 100 * c.mill.fraction_of_critical, m.critical_speed_rpm,
              m.omega * 60 / (2 * M_PI), m.omega);
  std::printf("  charge: %zu particles, %.2f kg in the slice; walls: %zu triangles\n", n,
              m.charge_mass, m.walls.triangle_count());
  std::printf("  time step %.3e s = shortest contact time %.3e s / %.1f (impact speed %.2f m/s); "
              "stable limit %.3e s; Rayleigh step %.3e s (dt = %.2f of it)\n",
              dt, m.shortest_contact_time, m.shortest_contact_time / dt, m.impact_speed,
              m.stable_time_step, m.rayleigh_time_step, dt / m.rayleigh_time_step);
  std::printf("  backend %s%s, precision %s\n", backend == charge::Backend::cuda ? "cuda " : "cpu",
              backend == charge::Backend::cuda ? charge::cuda_device_name().c_str() : "",
              charge::precision_name);
  if (coupler) {
    std::printf("  deformable liner: %llu hexahedra, %llu DoFs, %s; structure step %.3e s (stable %.3e s with a "
                "contact spring of %.3g N/m and dashpot of %.3g N s/m per surface vertex): %d charge step(s) per "
                "exchange\n",
                (unsigned long long)coupler->cell_count(), (unsigned long long)coupler->dof_count(),
                c.mill.periodic ? "periodic charge slice on a plane-strain liner slice"
                                : "end walls on a liner of the same length",
                coupler->structure_time_step(), coupler->stable_structure_time_step(), coupler->contact_stiffness(),
                coupler->contact_damping(), coupler->charge_steps_per_exchange());
    if (coupler->added_mass() > 0)
      std::printf("  selective mass scaling: %.4g kg added to the contact-surface vertices, %.2f%% of the liner's "
                  "%.4g kg (Coupling/Added mass limit %.2f%%)\n",
                  coupler->added_mass(), 100 * coupler->added_mass() / coupler->liner_mass(), coupler->liner_mass(),
                  100 * c.coupling.added_mass_limit);
    if (coupler->charge_step_reduced())
      std::printf("  the charge steps at %.3e s, the largest step the structure allows within Coupling/Added mass "
                  "limit: its own step was longer; a coarser liner mesh (Liner mesh) or a larger limit would allow "
                  "a longer one\n",
                  dt);
  } else {
    std::printf("  rigid liner: the liner mesh's contact surface, undeformed\n");
  }

  // Output only after every check passed.
  const fs::path dir = c.run.output_directory;
  fs::create_directories(dir);
  ResultFile result((dir / "result.h5").string());
  result.write_text("/case/parameters", c.text);
  result.set_attribute("/case", "tumbler_version", std::string(TUMBLER_VERSION));
  result.set_attribute("/case", "backend", std::string(backend == charge::Backend::cuda ? "cuda" : "cpu"));
  result.set_attribute("/case", "precision", std::string(charge::precision_name));
  result.set_attribute("/case", "device", backend == charge::Backend::cuda ? charge::cuda_device_name() : "cpu");
  result.set_attribute("/case", "time_step_s", dt);
  result.set_attribute("/case", "particles", double(n));
  result.set_attribute("/case", "liner", std::string(coupler ? "deformable" : "rigid"));

  auto solver = charge::make_charge_solver(m.setup, backend);
  const double ramp_start = c.mill.settling_time;
  const double ramp_end = ramp_start + c.mill.spin_up_time;
  const double end_angle_after_ramp = c.mill.revolutions * 2 * M_PI;
  // The angle turned during the ramp is omega * spin_up / 2; the run ends at ramp_end plus
  // the revolutions at full speed. Everything advances in whole exchanges.
  const double t_end = ramp_end + (m.omega > 0 ? end_angle_after_ramp / m.omega : 0.0);
  const long long quantum = coupler ? coupler->charge_steps_per_exchange() : 1;
  auto whole_exchanges = [quantum](double steps) {
    return std::max(quantum, quantum * (long long)std::llround(steps / double(quantum)));
  };
  const long long total_steps = quantum * (long long)std::ceil(std::round(t_end / dt) / double(quantum));
  const long long sample_steps = whole_exchanges(c.run.sample_interval / dt);
  const long long sensor_steps =
      coupler ? whole_exchanges(c.structure.sample_angle_deg * M_PI / 180 / std::max(m.omega, 1e-12) / dt) : 0;
  const int field_every = std::max(1, int(std::lround(c.run.field_interval / c.run.sample_interval)));
  const int frame_every = c.run.frame_interval > 0
                              ? std::max(1, int(std::lround(c.run.frame_interval / c.run.sample_interval)))
                              : 0;
  const double scale = c.mill.full_length / c.mill.slice_length;

  ChargeFieldAverage field(R, c.mill.slice_length, c.run.radial_bins, c.run.angular_bins);
  std::vector<double> ts, revs, torque, power, power_full;
  std::vector<double> revolution_mean;
  double angle_at_ramp_end = 0, revolution_energy = 0, revolution_time = 0;
  int revolution_index = 0;
  std::vector<std::pair<double, std::string>> particle_frames, liner_frames, surface_frames;
  std::vector<std::array<int, 3>> tris;
  for (const auto& t : m.walls.triangles) tris.push_back({int(t[0]), int(t[1]), int(t[2])});
  EnergyLedger ledger(m.setup.gravity);
  double drive_work = 0;  // slice [J]
  auto energy_state = [&]() {
    EnergyLedger::State e = ledger.charge_state(*solver);
    e.drive_work = drive_work;
    if (coupler) {
      const LinerEnergy l = coupler->energy();
      e.liner_stored = l.stored;
      e.liner_work = l.charge_work;
      e.rubber_dissipation = l.rubber_dissipation;
      e.liner_body_work = l.body_force_work;
    }
    return e;
  };

  // Every sample checks that no particle has gone through the liner (charge_containment.h).
  double wall_radius = 0, largest_radius = 0;
  for (const auto& v : m.walls.vertices) wall_radius = std::max(wall_radius, std::hypot(double(v[0]), double(v[1])));
  for (const charge::real r : m.setup.radius) largest_radius = std::max(largest_radius, double(r));
  const ChargeContainment containment =
      charge_containment(wall_radius, largest_radius, c.mill.periodic, c.mill.slice_length);

  const auto wall_start = std::chrono::steady_clock::now();
  long long sample = 0, step = 0, next_power = sample_steps, next_sensor = sensor_steps;
  bool steady = false;
  auto steady_wall_start = std::chrono::steady_clock::now();
  while (step < total_steps) {
    const double t = solver->time();
    double omega = 0, omega_dot = 0;
    if (t >= ramp_end - 0.5 * dt) omega = m.omega;
    else if (t > ramp_start) {
      omega = m.omega * (t - ramp_start) / std::max(c.mill.spin_up_time, 1e-12);
      omega_dot = m.omega / std::max(c.mill.spin_up_time, 1e-12);
    }
    solver->set_shell_omega(omega);
    const long long target = std::min({next_power, coupler ? next_sensor : total_steps, total_steps});
    const long long steps = target - step;
    if (coupler) {
      for (long long k = 0; k < steps / quantum; ++k) coupler->exchange(*solver, omega, omega_dot);
    } else {
      solver->advance(int(steps));
    }
    step = target;
    const bool full_speed = solver->time() > ramp_end;
    if (full_speed && !steady) {
      steady = true;
      steady_wall_start = std::chrono::steady_clock::now();
      angle_at_ramp_end = solver->shell_angle();
      ledger.start(energy_state());
      if (coupler) coupler->start_steady_state(*solver, angle_at_ramp_end);
    }
    if (coupler && step == next_sensor) {
      coupler->sample(solver->time(), solver->shell_angle());
      next_sensor += sensor_steps;
    }
    if (step != next_power && step != total_steps) continue;
    const long long power_steps = step - (next_power - sample_steps);
    next_power += sample_steps;
    ++sample;
    const double T = solver->take_mean_wall_torque();
    const double P = -T * omega;
    drive_work += P * power_steps * dt;
    ts.push_back(solver->time());
    revs.push_back(solver->shell_angle() / (2 * M_PI));
    torque.push_back(T);
    power.push_back(P);
    power_full.push_back(P * scale);
    const charge::ParticleSnapshot now = solver->snapshot();
    if (const long long lost = first_particle_outside(now, containment); lost >= 0)
      throw std::runtime_error(lost_particle_message(now, lost, containment, solver->time()));
    if (full_speed) {
      revolution_energy += P * scale * power_steps * dt;
      revolution_time += power_steps * dt;
      const int rev = int((solver->shell_angle() - angle_at_ramp_end) / (2 * M_PI));
      if (rev > revolution_index) {
        revolution_mean.push_back(revolution_energy / revolution_time);
        revolution_energy = revolution_time = 0;
        revolution_index = rev;
        ledger.close_revolution(energy_state());
      }
      if (sample % field_every == 0) field.add(now);
    }
    if (frame_every && sample % frame_every == 0) {
      const charge::ParticleSnapshot& p = now;
      ParticleFrame f;
      for (std::size_t k = 0; k < p.position.size(); ++k) {
        f.position.push_back({p.position[k].x, p.position[k].y, p.position[k].z});
        f.velocity.push_back({p.velocity_now[k].x, p.velocity_now[k].y, p.velocity_now[k].z});
        f.radius.push_back(p.radius[k]);
        f.material.push_back(p.material[k]);
        f.id.push_back(int(k));
      }
      const std::string name = fmt::format("particles_{:05d}.vtp", particle_frames.size());
      write_particles_vtp((dir / name).string(), f);
      particle_frames.emplace_back(solver->time(), name);
      if (coupler) {
        coupler->collect_wear(*solver);
        const auto files = coupler->write_frame(dir.string(), unsigned(liner_frames.size()));
        liner_frames.emplace_back(solver->time(), files[0]);
        surface_frames.emplace_back(solver->time(), files[1]);
      } else {
        const double a = solver->shell_angle();
        std::vector<std::array<double, 3>> verts;
        for (const auto& v : m.walls.vertices)
          verts.push_back({std::cos(a) * v[0] - std::sin(a) * v[1], std::sin(a) * v[0] + std::cos(a) * v[1], v[2]});
        const std::string liner_name = fmt::format("liner_{:05d}.vtp", liner_frames.size());
        std::vector<double> tag(m.walls.triangle_tag.begin(), m.walls.triangle_tag.end());
        write_surface_vtp((dir / liner_name).string(), verts, tris, {{"segment", tag}});
        liner_frames.emplace_back(solver->time(), liner_name);
      }
    }
    if (progress) {
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
      const double rate = double(n) * solver->statistics().steps / std::max(seconds, 1e-9);
      const double frac = double(step) / double(total_steps);
      draw_progress(frac, solver->shell_angle() / (2 * M_PI), solver->time(), rate,
                    seconds / std::max(frac, 1e-9) * (1 - frac));
    }
  }
  if (progress) std::fprintf(stderr, "\n");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  RunSummary s;
  s.particles = (long long)n;
  s.particle_steps_per_second = double(n) * solver->statistics().steps / std::max(seconds, 1e-9);
  if (revolution_time > 0.5 * 2 * M_PI / std::max(m.omega, 1e-12)) {
    revolution_mean.push_back(revolution_energy / revolution_time);
    ledger.close_revolution(energy_state());  // the last, partial revolution
  }

  // Mean power: from the 2nd revolution on, or everything at full speed if fewer.
  double sum = 0, weight = 0;
  for (std::size_t k = 0; k < ts.size(); ++k) {
    if (ts[k] <= ramp_end) continue;
    const double rev = (revs[k] * 2 * M_PI - angle_at_ramp_end) / (2 * M_PI);
    if (revolution_mean.size() >= 2 && rev < 1.0) continue;
    sum += power_full[k];
    weight += 1;
  }
  s.mean_power_full_length_W = weight > 0 ? sum / weight : 0;

  result.write_vector("/time_series/time", ts, "s");
  result.write_vector("/time_series/revolutions", revs, "1");
  result.write_vector("/time_series/torque", torque, "N m");
  result.write_vector("/time_series/power", power, "W");
  result.write_vector("/time_series/power_full_length", power_full, "W");
  result.write_vector("/power/revolution_mean", revolution_mean, "W");
  result.set_attribute("/power", "mean_net_power_W", s.mean_power_full_length_W);
  result.set_attribute("/power", "slice_length_m", c.mill.slice_length);
  result.set_attribute("/power", "full_length_m", c.mill.full_length);

  // Spectra.
  const charge::CollisionSpectrum sp = solver->spectrum();
  std::vector<double> edges;
  for (int b = 0; b <= sp.bins; ++b) edges.push_back(std::pow(10.0, sp.log10_min_energy + b / sp.bins_per_decade));
  result.write_vector("/spectra/bin_edges", edges, "J");
  result.set_attribute("/spectra", "useful_threshold_J", sp.useful_threshold);
  const int nm = m.setup.material_count;
  for (int a = 0; a < nm; ++a)
    for (int b = a; b < nm; ++b) {
      const int type = charge::pair_type_index(a, b, nm);
      const std::string g = "/spectra/" + pair_name(m.material_names, a, b);
      std::vector<double> counts[2], energy[2];
      double total[2] = {0, 0};
      for (int kind = 0; kind < 2; ++kind)
        for (int bin = 0; bin < sp.bins; ++bin) {
          const std::size_t at = (std::size_t(type) * 2 + kind) * sp.bins + bin;
          counts[kind].push_back(double(sp.count[at]));
          energy[kind].push_back(sp.energy[at]);
          total[kind] += sp.energy[at];
        }
      result.write_vector(g + "/normal_count", counts[0], "1");
      result.write_vector(g + "/normal_energy", energy[0], "J");
      result.write_vector(g + "/shear_count", counts[1], "1");
      result.write_vector(g + "/shear_energy", energy[1], "J");
      result.set_attribute(g, "useful_share", total[0] > 0 ? sp.useful_energy[type] / total[0] : 0.0);
      result.set_attribute(g, "useful_count", double(sp.useful_count[type]));
      result.set_attribute(g, "total_normal_energy_J", total[0]);
      result.set_attribute(g, "total_shear_energy_J", total[1]);
    }

  // Averaged charge field and toe/shoulder in the band just inside the lifter tips.
  double d_mean = 0;
  for (const auto& k : c.mill.classes) d_mean += k.mass_fraction * k.diameter;
  const double tip = R - c.mill.profile.lifter_height;
  const auto ts_angles = field.toe_and_shoulder(tip - 3 * d_mean, tip);
  s.toe_deg = ts_angles.toe_deg;
  s.shoulder_deg = ts_angles.shoulder_deg;
  s.toe_found = ts_angles.found && field.samples() > 0;
  result.write_vector("/charge_field/radius_edges", field.radius_edges(), "m");
  result.write_vector("/charge_field/angle_edges_deg", field.angle_edges_deg(), "deg");
  result.write_matrix("/charge_field/solid_fraction", c.run.radial_bins, c.run.angular_bins, field.solid_fraction(), "1");
  result.write_matrix("/charge_field/velocity_radial", c.run.radial_bins, c.run.angular_bins, field.radial_velocity(), "m/s");
  result.write_matrix("/charge_field/velocity_tangential", c.run.radial_bins, c.run.angular_bins, field.tangential_velocity(), "m/s");
  result.set_attribute("/charge_field", "toe_angle_deg", s.toe_deg);
  result.set_attribute("/charge_field", "shoulder_angle_deg", s.shoulder_deg);
  result.set_attribute("/charge_field", "samples", double(field.samples()));
  result.set_attribute("/charge_field", "angle_convention",
                       std::string("sensor: 0 deg at 9 o'clock, growing with the counterclockwise rotation"));
  result.set_attribute("/performance", "particle_steps_per_s", s.particle_steps_per_second);
  result.set_attribute("/performance", "wall_seconds", seconds);
  result.set_attribute("/performance", "steady_wall_seconds",
                       steady ? std::chrono::duration<double>(std::chrono::steady_clock::now() - steady_wall_start).count()
                              : 0.0);
  ledger.write(result);
  if (coupler) {
    coupler->collect_wear(*solver);
    const double steady_duration = steady ? solver->time() - ramp_end : 0.0;
    coupler->write_results(result, steady_duration, scale, true);
    const CouplingTimers tm = coupler->timers();
    s.timers = tm;
    s.coupled = true;
    s.charge_steps_per_exchange = coupler->charge_steps_per_exchange();
    s.structure_time_step = coupler->structure_time_step();
    s.signature = coupler->signature_summary();
    result.set_attribute("/performance", "charge_seconds", tm.charge);
    result.set_attribute("/performance", "structure_seconds", tm.structure);
    result.set_attribute("/performance", "exchange_seconds", tm.exchange);
    result.set_attribute("/coupling", "charge_steps_per_exchange", double(coupler->charge_steps_per_exchange()));
    result.set_attribute("/coupling", "structure_time_step_s", coupler->structure_time_step());
    result.set_attribute("/coupling", "stable_structure_time_step_s", coupler->stable_structure_time_step());
    result.set_attribute("/coupling", "contact_stiffness_N_per_m", coupler->contact_stiffness());
    result.set_attribute("/coupling", "contact_damping_N_s_per_m", coupler->contact_damping());
    result.set_attribute("/coupling", "added_mass_kg", coupler->added_mass());
    result.set_attribute("/coupling", "liner_mass_kg", coupler->liner_mass());
    result.set_attribute("/coupling", "axial", std::string(c.mill.periodic ? "periodic charge slice, plane-strain liner"
                                                                           : "end walls, liner of the same length"));
    std::printf("  contact-steps with a ball's centre behind a liner face, at full speed: %.0f\n",
                coupler->behind_face_contact_steps());
    std::printf("  wall time: charge %.1f s, structure %.1f s, exchange %.1f s (%.1f%%)\n", tm.charge, tm.structure,
                tm.exchange, 100 * tm.exchange / std::max(tm.charge + tm.structure + tm.exchange, 1e-12));
  }
  for (const EnergyLedger::Revolution& r : ledger.revolutions())
    s.energy_relative_residual.push_back(r.relative_residual);
  if (!particle_frames.empty()) {
    write_pvd((dir / "particles.pvd").string(), particle_frames);
    write_pvd((dir / "liner.pvd").string(), liner_frames);
    if (!surface_frames.empty()) write_pvd((dir / "liner_surface.pvd").string(), surface_frames);
  }
  s.result_file = result.finalize();

  std::printf("  mean net power, full length: %.2f kW (slice %.3f kW)\n", s.mean_power_full_length_W / 1e3,
              s.mean_power_full_length_W / scale / 1e3);
  if (s.toe_found)
    std::printf("  toe %.1f deg, shoulder %.1f deg (sensor convention: 0 at 9 o'clock, growing with rotation)\n",
                s.toe_deg, s.shoulder_deg);
  std::printf("  %.3g particle-steps/s over %.1f s wall time\n", s.particle_steps_per_second, seconds);
  std::printf("  wrote %s\n", s.result_file.c_str());
  if (c.run.plots && std::string(TUMBLER_PLOT_SCRIPT).size() && fs::exists("/usr/bin/python3")) {
    const std::string cmd = "/usr/bin/python3 '" + std::string(TUMBLER_PLOT_SCRIPT) + "' '" + s.result_file +
                            "' --out '" + dir.string() + "'";
    if (std::system(cmd.c_str()) != 0) std::printf("  (plotting failed; the HDF5 result is complete)\n");
  }
  return s;
}

}  // namespace tumbler::coupling
