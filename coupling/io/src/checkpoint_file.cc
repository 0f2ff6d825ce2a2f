#include "tumbler/coupling/io/checkpoint_file.h"

#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "tumbler/charge/config.h"
#include "tumbler/coupling/io/result_file.h"
#include "tumbler/coupling/io/result_reader.h"

namespace tumbler::coupling::io {
namespace {

constexpr double kFormat = 1;  ///< the layout below; another is refused

/// Writes each member it is shown under the group it is in (ArchiveIn reads them back): one
/// `archive` function per state names every member once for both.
class ArchiveOut {
 public:
  explicit ArchiveOut(ResultFile& f) : f_(f) {}
  static constexpr bool reading = false;
  void number(const char* name, double& v) { f_.write_vector(at(name), std::vector<double>{v}); }
  template <class T>
  void integer(const char* name, T& v) {
    static_assert(std::is_integral_v<T>);
    f_.write_vector(at(name), std::vector<long long>{static_cast<long long>(v)});
  }
  void numbers(const char* name, std::vector<double>& v) { f_.write_vector(at(name), v); }
  template <class T>
  void plain(const char* name, std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    f_.write_bytes(at(name), v.data(), v.size() * sizeof(T));
  }
  template <class T, std::size_t N>
  void plain(const char* name, std::array<T, N>& v) {
    std::vector<T> all(v.begin(), v.end());
    plain(name, all);
  }
  void enter(const char* group) { prefix_ += std::string(group) + "/"; }
  void leave() { prefix_.erase(prefix_.find_last_of('/', prefix_.size() - 2) + 1); }

 private:
  std::string at(const char* name) const { return prefix_ + name; }
  ResultFile& f_;
  std::string prefix_ = "/";
};

class ArchiveIn {
 public:
  explicit ArchiveIn(const ResultReader& r) : r_(r) {}
  static constexpr bool reading = true;
  void number(const char* name, double& v) { v = one(name); }
  template <class T>
  void integer(const char* name, T& v) {
    v = static_cast<T>(one(name));
  }
  void numbers(const char* name, std::vector<double>& v) { v = r_.read_vector(at(name)); }
  template <class T>
  void plain(const char* name, std::vector<T>& v) {
    const std::vector<unsigned char> bytes = r_.read_bytes(at(name));
    if (bytes.size() % sizeof(T) != 0)
      bad(name, std::to_string(bytes.size()) + " bytes, not a whole number of " +
                    std::to_string(sizeof(T)) + "-byte items");
    v.resize(bytes.size() / sizeof(T));
    if (!bytes.empty())
      std::memcpy(static_cast<void*>(v.data()), bytes.data(), bytes.size());
  }
  template <class T, std::size_t N>
  void plain(const char* name, std::array<T, N>& v) {
    std::vector<T> all;
    plain(name, all);
    if (all.size() != N)
      bad(name, std::to_string(all.size()) + " values for " + std::to_string(N));
    std::copy(all.begin(), all.end(), v.begin());
  }
  void enter(const char* group) { prefix_ += std::string(group) + "/"; }
  void leave() { prefix_.erase(prefix_.find_last_of('/', prefix_.size() - 2) + 1); }

 private:
  std::string at(const char* name) const { return prefix_ + name; }
  double one(const char* name) const {
    const std::vector<double> v = r_.read_vector(at(name));
    if (v.size() != 1)
      bad(name, std::to_string(v.size()) + " values for one");
    return v[0];
  }
  [[noreturn]] void bad(const char* name, const std::string& why) const {
    throw std::runtime_error(r_.path() + ": checkpoint dataset " + at(name) + ": " + why);
  }
  const ResultReader& r_;
  std::string prefix_ = "/";
};

/// The group `name` for the archive's members inside `f`.
template <class A, class F>
void in_group(A& a, const char* name, F f) {
  a.enter(name);
  f();
  a.leave();
}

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
  for (auto [name, v] : {std::pair{"position", &s.position}, {"velocity", &s.velocity},
                         {"spin", &s.spin}, {"force", &s.force}, {"torque", &s.torque},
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
  in_group(a, "particle_list", [&] { archive(a, s.particle_list); });
  in_group(a, "wall_list", [&] { archive(a, s.wall_list); });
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
  in_group(a, "work", [&] { archive(a, s.work); });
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
  in_group(a, "shell_work", [&] { archive(a, s.shell_work); });
  a.number("shell_body_power", s.shell_last_power.body);
  a.number("shell_damping_power", s.shell_last_power.damping);
}

template <class A>
void archive(A& a, exchange::LinerCouplerState& s) {
  in_group(a, "liner", [&] { archive(a, s.liner); });
  a.plain("pulp_share", s.pulp_share);
  a.integer("pulp_exchanges_left", s.pulp_exchanges_left);
  a.integer("last_with_pulp", s.last_with_pulp);
  a.integer("exchanges_since_take", s.exchanges_since_take);
  a.numbers("sensor_impulse", s.sensor_impulse);
  a.plain("last_charge_impulse", s.last_charge_impulse);
}

std::vector<char> text_bytes(const std::string& s) {
  return std::vector<char>(s.begin(), s.end());
}

}  // namespace

void write_checkpoint(const std::string& path, const RunCheckpoint& c_in) {
  RunCheckpoint c = c_in;  // the archive names members through non-const references
  ResultFile f(path, ResultFile::EarlierFile::keep);
  f.set_attribute("/checkpoint", "format", kFormat);
  f.set_attribute("/checkpoint", "tumbler_version", TUMBLER_VERSION);
  f.set_attribute("/checkpoint", "precision", charge::precision_name);
  f.set_attribute("/checkpoint", "case_source", c.case_source);
  ArchiveOut a(f);
  std::vector<char> text = text_bytes(c.case_text);
  in_group(a, "checkpoint", [&] { a.plain("case_text", text); });
  in_group(a, "charge", [&] { archive(a, c.charge); });
  if (c.coupler)
    in_group(a, "coupler", [&] { archive(a, *c.coupler); });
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
  in_group(a, "checkpoint", [&] { a.plain("case_text", text); });
  c.case_text.assign(text.begin(), text.end());
  in_group(a, "charge", [&] { archive(a, c.charge); });
  if (r.exists("/coupler")) {
    c.coupler.emplace();
    in_group(a, "coupler", [&] { archive(a, *c.coupler); });
  }
  return c;
}

}  // namespace tumbler::coupling::io
