#include "tumbler/coupling/io/checkpoint_file.h"

#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "tumbler/charge/config.h"
#include "tumbler/coupling/io/result_file.h"
#include "tumbler/coupling/io/result_reader.h"
#include "tumbler/coupling/io/state_archive.h"

namespace tumbler::coupling::io {
namespace {

constexpr double kFormat = 2;  ///< the layout below; another is refused

template <class A>
void archive(A& a, charge::NeighbourListState& l) {
  a.plain("offset", l.offset);
  a.plain("partner", l.partner);
  a.plain("active", l.active);
  a.plain("history", l.history);
}

template <class A>
void archive(A& a, charge::ChargeState& s) {
  a.number("time", s.time);
  a.number("shell_angle", s.shell_angle);
  a.number("shell_omega", s.shell_omega);
  a.integer("steps", s.steps);
  a.integer("list_builds", s.list_builds);
  a.integer("particle_list_entries", s.particle_list_entries);
  a.integer("wall_list_entries", s.wall_list_entries);
  a.integer("steps_since_torque", s.steps_since_torque);
  a.integer("moved_half_skin", s.moved_half_skin);
  a.integer("walls_moved_half_skin", s.walls_moved_half_skin);
  a.integer("wall_bins_stale", s.wall_bins_stale);
  for (auto [name, v] : {std::pair{"position", &s.position},
                         {"velocity", &s.velocity},
                         {"spin", &s.spin},
                         {"force", &s.force},
                         {"torque", &s.torque},
                         {"position_at_build", &s.position_at_build},
                         {"shell_position_at_build", &s.shell_position_at_build},
                         {"wall_vertex", &s.wall_vertex},
                         {"wall_vertex_velocity", &s.wall_vertex_velocity},
                         {"wall_vertex_at_build", &s.wall_vertex_at_build},
                         {"wall_vertex_at_bins", &s.wall_vertex_at_bins},
                         {"corner_impulse", &s.corner_impulse},
                         {"vertex_impulse", &s.vertex_impulse}})
    a.plain(name, *v);
  a.plain("radius", s.radius);
  a.plain("mass", s.mass);
  a.plain("inertia", s.inertia);
  a.plain("wall_torque", s.wall_torque);
  a.plain("material", s.material);
  a.plain("id", s.id);
  a.plain("external_force", s.external_force);
  a.group("particle_list", [&] { archive(a, s.particle_list); });
  a.group("wall_list", [&] { archive(a, s.wall_list); });
  a.numbers("wear", s.wear);
  a.numbers("spectrum_energy", s.spectrum_energy);
  a.numbers("useful_energy", s.useful_energy);
  a.plain("spectrum_count", s.spectrum_count);
  a.plain("useful_count", s.useful_count);
}

template <class A>
void archive(A& a, structure::EnergyReport& e) {
  a.number("kinetic", e.kinetic);
  a.number("strain", e.strain);
  a.number("external_work", e.external_work);
  a.number("damping_dissipation", e.damping_dissipation);
  a.number("body_force_work", e.body_force_work);
}

template <class A>
void archive(A& a, structure::ExplicitLinerState& s) {
  a.number("dt", s.dt);
  a.number("dt_previous", s.dt_previous);
  a.number("t", s.t);
  a.integer("steps", s.steps);
  a.integer("revision", s.revision);
  a.integer("steps_since_start", s.steps_since_start);
  a.integer("started", s.started);
  a.number("frame_angle", s.frame.angle);
  a.number("frame_omega", s.frame.omega);
  a.number("frame_omega_dot", s.frame.omega_dot);
  a.plain("frame_gravity", s.frame.gravity);
  a.group("work", [&] { archive(a, s.work); });
  a.plain("last_power", s.last_power);
  a.number("added_mass", s.added_mass);
  a.number("strain_at_reset", s.strain_at_reset);
  a.integer("strain_reset_pending", s.strain_reset_pending);
  a.numbers("u", s.u);
  a.numbers("v", s.v);
  a.numbers("v_previous", s.v_previous);
  a.numbers("f_int", s.f_int);
  a.numbers("surface_forces", s.surface_forces);
  a.numbers("shell", s.shell);
  a.numbers("shell_forces", s.shell_forces);
  a.group("shell_work", [&] { archive(a, s.shell_work); });
  a.number("shell_body_power", s.shell_last_power.body);
  a.number("shell_damping_power", s.shell_last_power.damping);
}

template <class A>
void archive(A& a, exchange::LinerCouplerState& s) {
  a.group("liner", [&] { archive(a, s.liner); });
  a.plain("pulp_share", s.pulp_share);
  a.integer("pulp_exchanges_left", s.pulp_exchanges_left);
  a.integer("last_with_pulp", s.last_with_pulp);
  a.integer("exchanges_since_take", s.exchanges_since_take);
  a.numbers("sensor_impulse", s.sensor_impulse);
  a.plain("last_charge_impulse", s.last_charge_impulse);
}

template <class A>
void archive(A& a, charge::SphTimeStep& t) {
  a.number("acoustic", t.acoustic);
  a.number("force", t.force);
  a.number("viscous", t.viscous);
  a.number("chosen", t.chosen);
  a.number("sound_speed", t.sound_speed);
  a.number("depth", t.depth);
}

template <class A>
void archive(A& a, charge::SphFluidState& s) {
  a.number("time", s.time);
  a.integer("steps", s.steps);
  a.group("step", [&] { archive(a, s.step); });
  a.integer("fluid", s.fluid);
  a.plain("wall_binding", s.wall_binding);
  for (auto [name, v] : {std::pair{"position", &s.position},
                         {"velocity", &s.velocity},
                         {"viscous_velocity", &s.viscous_velocity},
                         {"acceleration", &s.acceleration},
                         {"coupling_acceleration", &s.coupling_acceleration},
                         {"wall_vertex", &s.wall_vertex},
                         {"wall_vertex_velocity", &s.wall_vertex_velocity},
                         {"wall_force", &s.wall_force},
                         {"wall_impulse", &s.wall_impulse},
                         {"ball_position", &s.ball_position},
                         {"ball_velocity", &s.ball_velocity},
                         {"ball_force", &s.ball_force}})
    a.plain(name, *v);
  for (auto [name, v] : {std::pair{"density", &s.density},
                         {"pressure", &s.pressure},
                         {"viscosity", &s.viscosity},
                         {"voidage", &s.voidage},
                         {"ball_radius", &s.ball_radius},
                         {"ball_weight", &s.ball_weight}})
    a.plain(name, *v);
  a.plain("id", s.id);
  a.group("porous", [&] {
    charge::SphPorousField& f = s.porous;
    a.integer("radial", f.radial);
    a.integer("angular", f.angular);
    a.number("outer_radius", f.outer_radius);
    a.number("diameter", f.diameter);
    a.plain("solid_fraction", f.solid_fraction);
    a.plain("solid_velocity", f.solid_velocity);
  });
}

template <class A>
void archive(A& a, exchange::SlurryCouplerState& s) {
  a.integer("filled", s.filled);
  if (s.filled)
    a.group("fluid", [&] { archive(a, s.fluid); });
  a.integer("steps_per_fluid_step", s.steps_per_fluid_step);
  a.integer("exchanges_per_fluid_step", s.exchanges_per_fluid_step);
  a.integer("pending", s.pending);
  a.number("torque_time", s.torque_time);
  a.number("torque_sum", s.torque_sum);
  a.numbers("record_time", s.record.time);
  a.numbers("record_torque", s.record.torque);
  a.numbers("record_power", s.record.power);
  a.numbers("record_max_speed", s.record.max_speed);
  a.numbers("porous_fraction", s.porous_fraction);
  a.numbers("porous_momentum", s.porous_momentum);
  a.number("porous_refreshed_at", s.porous_refreshed_at);
}

template <class A>
void archive_input_files(A& a, std::vector<CheckpointInputFile>& files) {
  std::size_t count = files.size();
  a.integer("input_files", count);
  files.resize(count);
  for (std::size_t k = 0; k < count; ++k)
    a.group("input_file_" + std::to_string(k), [&] {
      CheckpointInputFile& f = files[k];
      std::vector<char> parameter(f.parameter.begin(), f.parameter.end()),
          path(f.path.begin(), f.path.end());
      a.plain("parameter", parameter);
      a.plain("path", path);
      a.plain("bytes", f.bytes);
      f.parameter.assign(parameter.begin(), parameter.end());
      f.path.assign(path.begin(), path.end());
    });
}

std::vector<char> text_bytes(const std::string& s) {
  return std::vector<char>(s.begin(), s.end());
}

}  // namespace

void write_checkpoint(const std::string& path,
                      const RunCheckpoint& c_in,
                      const std::function<void(ArchiveOut&)>& run_state) {
  RunCheckpoint c = c_in;  // the archive names members through non-const references
  ResultFile f(path, ResultFile::EarlierFile::keep);
  f.set_attribute("/checkpoint", "format", kFormat);
  f.set_attribute("/checkpoint", "tumbler_version", TUMBLER_VERSION);
  f.set_attribute("/checkpoint", "precision", charge::precision_name);
  f.set_attribute("/checkpoint", "case_source", c.case_source);
  ArchiveOut a(f);
  std::vector<char> text = text_bytes(c.case_text);
  a.group("checkpoint", [&] {
    a.plain("case_text", text);
    archive_input_files(a, c.input_files);
  });
  a.group("charge", [&] { archive(a, c.charge); });
  if (c.coupler)
    a.group("coupler", [&] { archive(a, *c.coupler); });
  if (c.slurry)
    a.group("slurry", [&] { archive(a, *c.slurry); });
  if (run_state)
    a.group("run", [&] { run_state(a); });
  f.finalize();
}

RunCheckpoint read_checkpoint(const std::string& path) {
  const ResultReader r(path);
  if (!r.exists("/checkpoint") || !r.has_attribute("/checkpoint", "format"))
    throw std::runtime_error(path + ": not a Tumbler checkpoint (no /checkpoint format)");
  if (r.attribute("/checkpoint", "format") != kFormat)
    throw std::runtime_error(path + ": checkpoint format " +
                             std::to_string(r.attribute("/checkpoint", "format")) +
                             ", this build reads format " + std::to_string(kFormat));
  const std::string version = r.text_attribute("/checkpoint", "tumbler_version");
  if (version != TUMBLER_VERSION)
    throw std::runtime_error(path + ": a checkpoint of Tumbler " + version + ", this is " +
                             TUMBLER_VERSION + " (resume it with the version that wrote it)");
  const std::string precision = r.text_attribute("/checkpoint", "precision");
  if (precision != charge::precision_name)
    throw std::runtime_error(path + ": a checkpoint of a " + precision +
                             "-precision build, this build is " + charge::precision_name);
  RunCheckpoint c;
  c.case_source = r.text_attribute("/checkpoint", "case_source");
  ArchiveIn a(r);
  std::vector<char> text;
  a.group("checkpoint", [&] {
    a.plain("case_text", text);
    archive_input_files(a, c.input_files);
  });
  c.case_text.assign(text.begin(), text.end());
  a.group("charge", [&] { archive(a, c.charge); });
  if (r.exists("/coupler")) {
    c.coupler.emplace();
    a.group("coupler", [&] { archive(a, *c.coupler); });
  }
  if (r.exists("/slurry")) {
    c.slurry.emplace();
    a.group("slurry", [&] { archive(a, *c.slurry); });
  }
  return c;
}

void read_run_state(const std::string& path, const std::function<void(ArchiveIn&)>& run_state) {
  const ResultReader r(path);
  if (!r.exists("/run"))
    throw std::runtime_error(path + ": a checkpoint without a run's state (/run)");
  ArchiveIn a(r);
  a.group("run", [&] { run_state(a); });
}

}  // namespace tumbler::coupling::io
