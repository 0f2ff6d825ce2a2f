#include "tumbler/coupling/liner_coupler.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <stdexcept>

#include <fmt/core.h>

#include "case_value_text.h"
#include "tumbler/charge/contact_calibration.h"
#include "tumbler/charge/contact_force.h"
#include "tumbler/coupling/angle_binned_signal.h"
#include "tumbler/coupling/case_error.h"
#include "tumbler/coupling/liner_commands.h"
#include "tumbler/coupling/liner_wear_map.h"
#include "tumbler/coupling/result_file.h"
#include "tumbler/coupling/signature_features.h"
#include "tumbler/coupling/vtk_output.h"
#include "tumbler/meshes/hex_mesh_quality.h"
#include "tumbler/meshes/profile_outline.h"
#include "tumbler/structure/liner_model.h"

namespace tumbler::coupling {
namespace {

using detail::str;
using structure::Vector3;
constexpr double kPi = 3.14159265358979323846;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// The lifter's own frame (shell frame): e_r outward along its centre line, e_t along the rotation.
struct LifterFrame {
  Vector3 er, et;
  double sensor_angle_deg;  ///< at shell angle 0, sensor convention (0 at 9 o'clock)
};

LifterFrame lifter_frame(const meshes::LinerProfile& p, unsigned k) {
  const double sensor = p.first_lifter_angle_deg + 360.0 * k / std::max(1u, p.lifter_count);
  const double phi = (180.0 + sensor) * kPi / 180.0;
  return {{std::cos(phi), std::sin(phi), 0.0}, {-std::sin(phi), std::cos(phi), 0.0}, sensor};
}

/// (u, v) of a lifter's frame (u along e_t, v up from the plate surface) at axial position z.
Vector3 lifter_point(const meshes::LinerProfile& p, const LifterFrame& f, std::array<double, 2> uv, double z) {
  const double r = p.liner_radius - uv[1];
  return {r * f.er[0] + uv[0] * f.et[0], r * f.er[1] + uv[0] * f.et[1], z};
}

meshes::SurfaceMesh surface_of(const structure::ContactSurface& s) {
  meshes::SurfaceMesh m;
  for (const Vector3& x : s.reference_position)
    m.vertices.push_back({x[0], x[1], x[2]});
  m.triangles = s.triangles;
  for (std::uint32_t f : s.triangle_face)
    m.triangle_tag.push_back(std::int32_t(f));
  return m;
}

/// The contact surface must be the charge's wall: on the Liner profile's outline and spanning the
/// slice the charge fills. Otherwise the case is bad (a .msh of another liner, or another length).
void check_surface_matches_charge_wall(const meshes::SurfaceMesh& s, const Case& c) {
  const std::string parameter = c.structure.gmsh_file.empty() ? "Liner mesh/Profile element size" : "Liner mesh/Gmsh file";
  const meshes::ProfileOutline o = meshes::make_outline(c.mill.profile);
  // The outline's chords and the mesh's chords both sample the same arcs; allow their sagitta.
  const double tol = std::max(2e-3, 0.05 * c.mill.profile.max_segment_length) + 0.02 * c.structure.mesh.profile_element_size;
  double z_lo = std::numeric_limits<double>::max(), z_hi = -z_lo;
  for (const auto& x : s.vertices) {
    z_lo = std::min(z_lo, x[2]);
    z_hi = std::max(z_hi, x[2]);
    const double best = nearest_outline_point(o, x[0], x[1]).distance;
    if (best > tol)
      throw CaseError(parameter, fmt::format("the liner's contact surface is not the charge's wall: its vertex ({:.4f}, "
                                             "{:.4f}, {:.4f}) m is {:.4f} m from the Liner profile's outline "
                                             "(allowed {:.4f} m); the mesh and the Liner subsection must describe "
                                             "the same liner",
                                             x[0], x[1], x[2], best, tol));
  }
  const double L = c.mill.slice_length, ztol = 1e-6 + 1e-6 * L;
  if (std::abs(z_lo) > ztol || std::abs(z_hi - L) > ztol)
    throw CaseError(c.structure.gmsh_file.empty() ? "Liner mesh/Full length" : "Liner mesh/Gmsh file",
                    fmt::format("the liner's contact surface spans z = [{}, {}] m but the charge fills the Mill's "
                                "Length [0, {}] m; both must be the same slice",
                                str(z_lo), str(z_hi), str(L)));
}

/// What a ball-liner contact puts on one surface vertex at its stiffest: the tangent stiffness
/// and the dashpot, each the larger of normal and tangential, over the size classes.
struct VertexContactLoad {
  double stiffness = 0;  ///< [N/m]
  double damping = 0;    ///< [N s/m]
};

/// The stiffest ball-liner impact at the impact speed, the law of contact_force.h with the
/// ball's mass as the effective mass (the wall as the charge sees it): Hertz K = 4/3 E* sqrt(R*),
/// (2/5) K delta^(5/2) = m v^2 / 2, normal k = 3/2 K sqrt(delta), c = gamma sqrt(K m) delta^(1/4),
/// tangential k_t = 8 G* sqrt(R* delta), c_t = 2 zeta sqrt(m k_t); linear k_n, c = 2 zeta sqrt(m k_n).
VertexContactLoad ball_liner_contact_load(const Case& c, const MillModel& m) {
  const int n = m.setup.material_count, liner = n - 1;
  VertexContactLoad load;
  for (const ChargeSizeClass& k : c.mill.classes) {
    const auto it = std::find(m.material_names.begin(), m.material_names.end(), k.material);
    const int mat = int(it - m.material_names.begin());
    const charge::ContactPairParameters& pair = m.setup.pair[std::size_t(mat) * n + liner];
    double density = 7800;
    for (const ChargeMaterial& cm : c.mill.materials)
      if (cm.name == k.material)
        density = cm.density;
    const double mass = kPi / 6 * std::pow(k.diameter, 3) * density;
    // A ball on a wall: R* = r and m* = m; the coefficients at the largest overlap of an impact
    // at the case's impact speed.
    const double r = 0.5 * k.diameter;
    const double delta = charge::impact_overlap(c.mill.model, pair, r, mass, m.impact_speed);
    const charge::ContactCoefficients law = charge::contact_coefficients(
        c.mill.model, pair, charge::real(r), charge::real(mass), charge::real(delta));
    const double k_n = law.normal_stiffness, c_n = law.normal_damping;
    const double k_t = law.tangential_stiffness, c_t = law.tangential_damping;
    load.stiffness = std::max({load.stiffness, k_n, k_t});
    load.damping = std::max({load.damping, c_n, c_t});
  }
  return load;
}

/// What one sensor lifter records.
struct LifterRecord {
  unsigned lifter = 0;
  LifterFrame frame{};
  unsigned sensor = 0, gauge = 0;
  std::vector<std::uint32_t> vertices;  ///< contact-surface vertices of the lifter's faces
  Vector3 impulse{0, 0, 0};             ///< on the lifter since the last sample [N s]
  double impulse_time = 0;
  std::vector<double> time, angle, revolution, deflection, force, force_t, force_r, section_t, section_r, strain;
  AngleBinnedSignal deflection_bins, force_bins, section_bins, strain_bins;
};

struct StressProbe {
  Vector3 point{};
  unsigned probe = 0;
  std::vector<double> von_mises, pressure, strain;
};

}  // namespace

meshes::SurfaceMesh rigid_liner_wall(const Case& c) {
  const meshes::HexMesh mesh = build_liner_mesh(c);
  meshes::SurfaceMesh s = meshes::boundary_surface(mesh, meshes::LinerBoundary::contact_surface);
  check_surface_matches_charge_wall(s, c);
  return s;
}

class LinerCoupler::Impl {
 public:
  explicit Impl(const Case& c);

  const Case& c;
  meshes::HexMesh mesh;
  std::unique_ptr<structure::LinerModel> model;
  meshes::SurfaceMesh wall;
  SurfaceTriangleMap triangles;
  int n = 1;
  bool charge_step_reduced = false;
  double dt_c = 0, dt_s = 0, dt_stable = 0, k_contact = 0, c_contact = 0, added_mass = 0, liner_mass = 0;
  std::vector<LifterRecord> lifters;
  std::vector<StressProbe> probes;
  std::vector<double> stress_time, max_von_mises;
  std::vector<double> revolution_max_von_mises;
  double steady_angle = -1;  ///< shell angle at full speed [rad]; < 0 before
  int revolution_of_max = -1;
  charge::WallWear wear;      ///< totals since full speed
  std::vector<charge::Vec3> positions_buffer, velocities_buffer;
  Vector3 gravity{0.0, -9.81, 0.0};  ///< the charge's, inertial frame
  std::vector<double> forces;
  std::size_t fixed_vertex_start = 0;
  std::vector<charge::Vec3> fixed_vertices;  ///< end walls and STL walls after the liner's vertices
  CouplingTimers timers;
  ExchangeImpulse last;

  void add_wear(const charge::WallWear& w);
  /// The revolution (of AngleBinnedSignal's count: passages of the lifter through 0 deg) from which
  /// signatures are averaged: the second full passage at full speed, or the first, or any there is.
  int first_steady_revolution(const LifterRecord& r) const {
    if (steady_angle < 0 || r.time.empty())
      return 0;
    const int r0 = int(std::floor((r.frame.sensor_angle_deg + steady_angle * 180.0 / kPi) / 360.0));
    const int last = int(std::floor((r.frame.sensor_angle_deg + r.revolution.back() * 360.0 +
                                     steady_angle * 180.0 / kPi) / 360.0));
    return last >= r0 + 2 ? r0 + 2 : last >= r0 + 1 ? r0 + 1 : r0;
  }
  void record_impulse(const std::vector<charge::Vec3>& impulse, double duration);
};

LinerCoupler::Impl::Impl(const Case& cs) : c(cs), mesh(build_liner_mesh(cs)) {
  const LinerStructureCase& sc = c.structure;
  structure::StructureOptions options = sc.options;
  if (c.mill.periodic && options.axial != structure::AxialConstraint::plane_strain)
    throw CaseError("Structure/Axial constraint", "a periodic charge slice (Mill/Axial boundary = periodic) needs a plane-strain "
                                       "liner slice (Structure/Axial = plane strain): free axial faces would let the "
                                       "slice's ends bulge where the periodic charge has none");
  model = std::make_unique<structure::LinerModel>(mesh, sc.materials, options, MPI_COMM_WORLD);
  wall = surface_of(model->contact_surface());
  check_surface_matches_charge_wall(wall, c);
  triangles = map_surface_triangles(wall, mesh, c.mill.profile);

  const meshes::LinerProfile& p = c.mill.profile;
  const double z_mid = 0.5 * (sc.mesh.z0 + sc.mesh.z1);
  const structure::ContactSurface& s = model->contact_surface();
  bool parts_known = false;
  for (const auto& f : mesh.faces)
    parts_known = parts_known || f.part >= 0;
  for (unsigned k : sc.sensor_lifters) {
    LifterRecord r;
    r.lifter = k;
    r.frame = lifter_frame(p, k);
    try {
      r.sensor = model->add_lifter_sensor(structure::lifter_sensor_definition(p, k, z_mid, sc.section_depth));
    } catch (const std::invalid_argument& e) {
      throw CaseError("Sensors/Lifters", e.what());
    }
    const Vector3 gauge = lifter_point(p, r.frame, sc.strain_gauge_position, z_mid);
    const Vector3 dir = sc.strain_gauge_radial ? Vector3{-r.frame.er[0], -r.frame.er[1], 0.0} : r.frame.et;
    try {
      r.gauge = model->add_point_probe({gauge, dir});
    } catch (const std::invalid_argument& e) {
      throw CaseError("Sensors/Strain gauge position", fmt::format("lifter {}: {}", k, e.what()));
    }
    // The lifter's vertices: those of its faces (every part but the plate); from a .msh, which
    // names no parts, those above the plate surface within the lifter's half pitch.
    std::vector<char> on(s.vertex_count(), 0);
    const double half_pitch = kPi / std::max(1u, p.lifter_count);
    for (std::size_t t = 0; t < s.triangles.size(); ++t) {
      const meshes::BoundaryFace& f = mesh.faces[s.triangle_face[t]];
      for (std::uint32_t v : s.triangles[t]) {
        const Vector3& x = s.reference_position[v];
        bool mine;
        if (parts_known) {
          mine = f.lifter == int(k) && f.part != int(meshes::SurfacePart::plate);
        } else {
          const double radial = x[0] * r.frame.er[0] + x[1] * r.frame.er[1];
          const double across = x[0] * r.frame.et[0] + x[1] * r.frame.et[1];
          mine = radial < p.liner_radius - 1e-3 && std::abs(std::atan2(across, radial)) < half_pitch;
        }
        if (mine)
          on[v] = 1;
      }
    }
    for (std::uint32_t v = 0; v < on.size(); ++v)
      if (on[v])
        r.vertices.push_back(v);
    lifters.push_back(std::move(r));
  }
  const LifterFrame first = lifter_frame(p, sc.sensor_lifters.front());
  for (std::size_t i = 0; i < sc.stress_points.size(); ++i) {
    StressProbe q;
    q.point = lifter_point(p, first, sc.stress_points[i], z_mid);
    try {
      q.probe = model->add_point_probe({q.point, {-first.er[0], -first.er[1], 0.0}});
    } catch (const std::invalid_argument& e) {
      throw CaseError("Sensors/Stress points", fmt::format("point {}: {}", i + 1, e.what()));
    }
    probes.push_back(std::move(q));
  }
}

void LinerCoupler::Impl::add_wear(const charge::WallWear& w) {
  const std::size_t nt = wall.triangle_count();
  auto add = [nt](std::vector<double>& total, const std::vector<double>& part) {
    total.resize(nt, 0.0);
    for (std::size_t t = 0; t < nt && t < part.size(); ++t)
      total[t] += part[t];
  };
  add(wear.normal_impulse, w.normal_impulse);
  add(wear.shear_impulse, w.shear_impulse);
  add(wear.normal_work, w.normal_work);
  add(wear.shear_work, w.shear_work);
  add(wear.normal_dissipation, w.normal_dissipation);
  add(wear.shear_dissipation, w.shear_dissipation);
  add(wear.impact_excess_energy, w.impact_excess_energy);
  add(wear.impact_angle_energy, w.impact_angle_energy);
  add(wear.impact_count, w.impact_count);
  add(wear.sliding_load, w.sliding_load);
  add(wear.behind_face_steps, w.behind_face_steps);
}

void LinerCoupler::Impl::record_impulse(const std::vector<charge::Vec3>& impulse, double duration) {
  for (LifterRecord& r : lifters) {
    for (std::uint32_t v : r.vertices) {
      r.impulse[0] += impulse[v].x;
      r.impulse[1] += impulse[v].y;
      r.impulse[2] += impulse[v].z;
    }
    r.impulse_time += duration;
  }
}

LinerCoupler::LinerCoupler(const Case& c) : impl_(std::make_unique<Impl>(c)) {}
LinerCoupler::~LinerCoupler() = default;

const meshes::SurfaceMesh& LinerCoupler::charge_wall() const { return impl_->wall; }

void LinerCoupler::choose_exchange(MillModel& mm) {
  Impl& d = *impl_;
  structure::LinerModel& model = *d.model;
  d.dt_c = mm.setup.time_step;
  d.gravity = {mm.setup.gravity.x, mm.setup.gravity.y, mm.setup.gravity.z};
  const VertexContactLoad law = ball_liner_contact_load(d.c, mm);
  d.k_contact = d.c.coupling.contact_stiffness > 0 ? d.c.coupling.contact_stiffness : law.stiffness;
  d.c_contact = d.c.coupling.contact_damping > 0 ? d.c.coupling.contact_damping : law.damping;
  d.liner_mass = model.mass();
  const double budget = d.c.coupling.added_mass_limit * d.liner_mass;
  const double safety = d.c.structure.options.time_step_safety;
  auto stable_step = [&] { return safety * model.critical_time_step(d.k_contact, d.c_contact); };
  auto needed_mass = [&](double dt) { return model.contact_surface_mass_needed(dt, d.k_contact, d.c_contact); };
  const double dt_unscaled = stable_step();
  const unsigned user_n = d.c.coupling.charge_steps_per_exchange;
  d.charge_step_reduced = false;
  if (user_n > 0) {
    d.n = int(user_n);
    const double dt = d.n * d.dt_c;
    const double needed = dt > dt_unscaled ? needed_mass(dt) : 0.0;
    if (!(needed <= budget))
      throw CaseError("Coupling/Charge steps per exchange",
                      fmt::format("{} charge steps of {:.4e} s make a structure step of {:.4e} s, above the stable "
                                  "step {:.4e} s (Structure/Time step safety x the critical step with a contact "
                                  "spring of {:.4g} N/m and dashpot of {:.4g} N s/m per surface vertex), and {}; the "
                                  "largest n allowed without added mass is {}",
                                  user_n, d.dt_c, dt, dt_unscaled, d.k_contact, d.c_contact,
                                  std::isfinite(needed)
                                      ? fmt::format("making it stable needs {:.4g} kg on the contact surface, above "
                                                    "Coupling/Added mass limit = {} of the liner's {:.4g} kg",
                                                    needed, d.c.coupling.added_mass_limit, d.liner_mass)
                                      : std::string("no added mass makes it stable: the liner's cells alone forbid it"),
                                  std::max(0, int(std::floor(dt_unscaled / d.dt_c)))));
  } else if (d.dt_c <= dt_unscaled) {
    d.n = std::max(1, int(std::floor(dt_unscaled / d.dt_c * (1 - 1e-12))));
  } else {
    // The exchange itself must be within the stable step: a ball's contact on a surface node is
    // part of the structure's fastest mode (holding its force over several structure steps, or
    // seeing the node only every charge step, lets that mode grow until cells invert). So the
    // structure steps with the charge, n = 1: with mass added to the contact-surface vertices
    // that need it when the budget allows, else with the charge stepping at the largest step
    // the budget makes stable.
    d.n = 1;
    if (!(needed_mass(d.dt_c) <= budget)) {
      double lo = dt_unscaled, hi = d.dt_c;
      for (int i = 0; i < 60 && hi - lo > 1e-9 * hi; ++i) {
        const double mid = 0.5 * (lo + hi);
        (needed_mass(mid) <= budget ? lo : hi) = mid;
      }
      d.dt_c = lo;
      mm.setup.time_step = lo;
      d.charge_step_reduced = true;
    }
  }
  d.dt_s = d.n * d.dt_c;
  // The model's stable mass carries its own hair of margin against round-off in the critical
  // step's closed form (LinerModel::scale_contact_surface_mass), so dt_s is asked for as it is.
  d.added_mass = d.dt_s > dt_unscaled ? model.scale_contact_surface_mass(d.dt_s, d.k_contact, d.c_contact) : 0.0;
  d.dt_stable = stable_step();
  model.set_time_step(d.dt_s, d.k_contact, d.c_contact);
  // The walls after the liner's (end walls, STL) stay where they are.
  d.fixed_vertex_start = d.wall.vertex_count();
  d.fixed_vertices.assign(mm.setup.wall_vertex.begin() + std::ptrdiff_t(d.fixed_vertex_start), mm.setup.wall_vertex.end());
}

int LinerCoupler::charge_steps_per_exchange() const { return impl_->n; }
bool LinerCoupler::charge_step_reduced() const { return impl_->charge_step_reduced; }
double LinerCoupler::structure_time_step() const { return impl_->dt_s; }
double LinerCoupler::stable_structure_time_step() const { return impl_->dt_stable; }
double LinerCoupler::contact_stiffness() const { return impl_->k_contact; }
double LinerCoupler::contact_damping() const { return impl_->c_contact; }
double LinerCoupler::added_mass() const { return impl_->added_mass; }
double LinerCoupler::liner_mass() const { return impl_->liner_mass; }
std::uint64_t LinerCoupler::dof_count() const { return impl_->model->dof_count(); }
std::uint64_t LinerCoupler::cell_count() const { return impl_->model->cell_count(); }

void LinerCoupler::exchange(charge::ChargeSolver& solver, double omega, double omega_dot) {
  Impl& d = *impl_;
  auto t0 = Clock::now();
  const std::vector<double> x = d.model->surface_positions();
  const std::vector<double> v = d.model->surface_velocities();
  const std::size_t nv = d.wall.vertex_count();
  auto& P = d.positions_buffer;
  auto& V = d.velocities_buffer;
  P.resize(nv + d.fixed_vertices.size());
  V.assign(P.size(), charge::Vec3{0, 0, 0});
  for (std::size_t i = 0; i < nv; ++i) {
    P[i] = charge::Vec3{charge::real(x[3 * i]), charge::real(x[3 * i + 1]), charge::real(x[3 * i + 2])};
    V[i] = charge::Vec3{charge::real(v[3 * i]), charge::real(v[3 * i + 1]), charge::real(v[3 * i + 2])};
  }
  std::copy(d.fixed_vertices.begin(), d.fixed_vertices.end(), P.begin() + std::ptrdiff_t(nv));
  solver.set_wall_vertices(P, V);
  const double angle0 = solver.shell_angle();
  d.timers.exchange += seconds_since(t0);

  t0 = Clock::now();
  solver.advance(d.n);
  d.timers.charge += seconds_since(t0);

  t0 = Clock::now();
  const std::vector<charge::Vec3> J = solver.take_vertex_impulse();
  const double duration = d.n * d.dt_c;
  d.forces.resize(3 * nv);
  for (std::size_t i = 0; i < nv; ++i) {
    d.forces[3 * i] = J[i].x / duration;
    d.forces[3 * i + 1] = J[i].y / duration;
    d.forces[3 * i + 2] = J[i].z / duration;
  }
  d.record_impulse(J, duration);
  d.model->set_surface_forces(d.forces);
  d.last = ExchangeImpulse{};
  for (std::size_t i = 0; i < nv; ++i) {
    d.last.given_by_charge[0] += J[i].x;
    d.last.given_by_charge[1] += J[i].y;
    d.last.given_by_charge[2] += J[i].z;
    for (int k = 0; k < 3; ++k)
      d.last.received_by_liner[k] += d.forces[3 * i + k] * d.dt_s;
  }
  d.timers.exchange += seconds_since(t0);

  t0 = Clock::now();
  structure::FrameState frame;
  frame.omega = omega;
  frame.omega_dot = omega_dot;
  frame.gravity = d.gravity;
  frame.angle = angle0;
  d.model->set_frame(frame);
  d.model->step();
  d.timers.structure += seconds_since(t0);
}

void LinerCoupler::start_steady_state(charge::ChargeSolver& solver, double shell_angle) {
  Impl& d = *impl_;
  d.steady_angle = shell_angle;
  solver.take_wall_wear();  // wear is counted at full speed only
  d.wear = charge::WallWear{};
  d.add_wear(charge::WallWear{});
  d.model->reset_stress_maxima();
}

void LinerCoupler::sample(double time, double shell_angle) {
  Impl& d = *impl_;
  const double shell_deg = shell_angle * 180.0 / kPi;
  const bool steady = d.steady_angle >= 0;
  for (LifterRecord& r : d.lifters) {
    const structure::LifterSensorReading s = d.model->read_lifter_sensor(r.sensor);
    const structure::PointProbeReading g = d.model->read_point_probe(r.gauge);
    const double dt = std::max(r.impulse_time, 1e-300);
    const Vector3 F{r.impulse[0] / dt, r.impulse[1] / dt, r.impulse[2] / dt};
    r.impulse = {0, 0, 0};
    r.impulse_time = 0;
    const double unwrapped = r.frame.sensor_angle_deg + shell_deg;
    const double ft = F[0] * r.frame.et[0] + F[1] * r.frame.et[1];
    const double fr = -(F[0] * r.frame.er[0] + F[1] * r.frame.er[1]);
    const double fmag = std::sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]);
    r.time.push_back(time);
    r.angle.push_back(std::fmod(std::fmod(unwrapped, 360.0) + 360.0, 360.0));
    r.revolution.push_back(steady ? (shell_angle - d.steady_angle) / (2 * kPi) : 0.0);
    r.deflection.push_back(s.deflection);
    r.force.push_back(fmag);
    r.force_t.push_back(ft);
    r.force_r.push_back(fr);
    r.section_t.push_back(s.section_tangential);
    r.section_r.push_back(s.section_radial);
    r.strain.push_back(g.strain);
    if (steady) {
      r.deflection_bins.add(unwrapped, s.deflection);
      r.force_bins.add(unwrapped, fmag);
      r.section_bins.add(unwrapped, s.section_tangential);
      r.strain_bins.add(unwrapped, g.strain);
    }
  }
  for (StressProbe& q : d.probes) {
    const structure::PointProbeReading g = d.model->read_point_probe(q.probe);
    q.von_mises.push_back(g.von_mises);
    q.pressure.push_back(g.pressure);
    q.strain.push_back(g.strain);
  }
  d.stress_time.push_back(time);
  d.max_von_mises.push_back(d.model->stress_summary().max_von_mises);
  if (steady) {
    d.model->update_stress_maxima();
    const int rev = int(std::floor((shell_angle - d.steady_angle) / (2 * kPi)));
    if (rev != d.revolution_of_max) {
      d.revolution_max_von_mises.push_back(0.0);
      d.revolution_of_max = rev;
    }
    d.revolution_max_von_mises.back() = std::max(d.revolution_max_von_mises.back(), d.max_von_mises.back());
  }
}

void LinerCoupler::collect_wear(charge::ChargeSolver& solver) { impl_->add_wear(solver.take_wall_wear()); }

double LinerCoupler::behind_face_contact_steps() const {
  double sum = 0;
  for (double x : impl_->wear.behind_face_steps)
    sum += x;
  return sum;
}

LinerEnergy LinerCoupler::energy() const {
  const structure::EnergyReport e = impl_->model->energies();
  return {e.kinetic + e.strain, e.external_work, e.damping_dissipation, e.body_force_work};
}

CouplingTimers LinerCoupler::timers() const { return impl_->timers; }
LinerCoupler::ExchangeImpulse LinerCoupler::last_exchange() const { return impl_->last; }
structure::LinerModel& LinerCoupler::model() { return *impl_->model; }

std::array<std::string, 2> LinerCoupler::write_frame(const std::string& directory, unsigned index) {
  Impl& d = *impl_;
  namespace fs = std::filesystem;
  fs::create_directories(fs::path(directory) / "liner_frames");
  const std::string volume = "liner_frames/" + d.model->write_vtu((fs::path(directory) / "liner_frames").string(),
                                                                  "liner", index);
  const std::vector<double> x = d.model->surface_positions();
  std::vector<std::array<double, 3>> verts(d.wall.vertex_count());
  std::vector<double> ux, uy, uz;
  for (std::size_t i = 0; i < verts.size(); ++i)
    verts[i] = {x[3 * i], x[3 * i + 1], x[3 * i + 2]};
  std::vector<std::array<int, 3>> tris;
  for (const auto& t : d.wall.triangles)
    tris.push_back({int(t[0]), int(t[1]), int(t[2])});
  // Triangle fields: the displacement of the centroid and the wear so far.
  const std::size_t nt = tris.size();
  std::vector<double> disp(nt), wear_n(nt), wear_s(nt), excess(nt), archard(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    double u2 = 0;
    for (int k = 0; k < 3; ++k) {
      double s = 0;
      for (int v = 0; v < 3; ++v)
        s += (verts[tris[t][v]][k] - d.wall.vertices[tris[t][v]][k]) / 3.0;
      u2 += s * s;
    }
    disp[t] = std::sqrt(u2);
    const double a = d.triangles.area[t];
    auto at = [t](const std::vector<double>& w) { return t < w.size() ? w[t] : 0.0; };
    wear_n[t] = at(d.wear.normal_dissipation) / a;
    wear_s[t] = at(d.wear.shear_dissipation) / a;
    excess[t] = at(d.wear.impact_excess_energy) / a;
    archard[t] = d.c.coupling.wear.archard_specific_wear_rate * at(d.wear.sliding_load) / a;
  }
  std::vector<double> part(d.triangles.part.begin(), d.triangles.part.end());
  const std::string surface = fmt::format("liner_frames/liner_surface_{:05d}.vtp", index);
  write_surface_vtp((fs::path(directory) / surface).string(), verts, tris,
                    {{"displacement_magnitude", disp},
                     {"normal_dissipation_per_area", wear_n},
                     {"shear_dissipation_per_area", wear_s},
                     {"impact_excess_energy_per_area", excess},
                     {"archard_depth", archard},
                     {"part", part}});
  return {volume, surface};
}

void LinerCoupler::write_results(ResultFile& result, double steady_duration, double scale, bool print) const {
  const Impl& d = *impl_;
  result.set_attribute("/sensors", "angle_convention",
                       std::string("lifter angle: 0 deg at 9 o'clock, growing with the rotation (90 at the bottom)"));
  result.set_attribute("/sensors", "deflection_convention",
                       std::string("tip minus base displacement along the lifter's tangential direction (+ along "
                                   "the rotation); the charge bends the lifter back, so loaded is negative"));
  for (const LifterRecord& r : d.lifters) {
    const std::string g = "/sensors/lifter_" + std::to_string(r.lifter);
    result.write_vector(g + "/time", r.time, "s");
    result.write_vector(g + "/angle_deg", r.angle, "deg");
    result.write_vector(g + "/revolution", r.revolution, "1");
    result.write_vector(g + "/deflection", r.deflection, "m");
    result.write_vector(g + "/contact_force", r.force, "N");
    result.write_vector(g + "/contact_force_tangential", r.force_t, "N");
    result.write_vector(g + "/contact_force_radial", r.force_r, "N");
    result.write_vector(g + "/section_force_tangential", r.section_t, "N");
    result.write_vector(g + "/section_force_radial", r.section_r, "N");
    result.write_vector(g + "/strain", r.strain, "1");
    result.set_attribute(g, "lifter", double(r.lifter));
    result.set_attribute(g, "scale_to_full_length", scale);
    result.set_attribute(g, "contact_force_lifter_vertices", double(r.vertices.size()));

    const int first = d.first_steady_revolution(r);
    const std::string b = g + "/by_angle";
    const AngleProfile defl = r.deflection_bins.profile(first);
    result.write_vector(b + "/angle_deg", defl.angle_deg, "deg");
    const std::pair<const char*, const AngleBinnedSignal*> series[] = {
        {"deflection", &r.deflection_bins}, {"contact_force", &r.force_bins},
        {"section_force_tangential", &r.section_bins}, {"strain", &r.strain_bins}};
    const char* units[] = {"m", "N", "N", "1"};
    for (int q = 0; q < 4; ++q) {
      const AngleProfile a = series[q].second->profile(first);
      const std::string name = b + "/" + series[q].first;
      result.write_vector(name + "_mean", a.mean, units[q]);
      result.write_vector(name + "_spread", a.spread, units[q]);
      result.write_vector(name + "_min", a.min, units[q]);
      result.write_vector(name + "_max", a.max, units[q]);
    }
    result.set_attribute(b, "first_revolution", double(first));
    result.set_attribute(b, "revolutions_used", double(defl.revolutions_used));

    std::vector<double> load(defl.mean.size());
    for (std::size_t i = 0; i < load.size(); ++i)
      load[i] = -defl.mean[i];
    const SignatureFeatures f = extract_signature_features(defl.angle_deg, load);
    const std::string fg = g + "/features";
    result.set_attribute(fg, "found", f.found ? 1.0 : 0.0);
    result.set_attribute(fg, "signal", std::string("-deflection (per-angle mean)"));
    result.set_attribute(fg, "message", f.message);
    result.set_attribute(fg, "toe_deg", f.toe_deg);
    result.set_attribute(fg, "shoulder_deg", f.shoulder_deg);
    result.set_attribute(fg, "largest_peak_deg", f.largest_peak_deg);
    result.set_attribute(fg, "largest_peak_height", f.largest_peak_height);
    result.set_attribute(fg, "peak_spacing_deg", f.peak_spacing_deg);
    result.set_attribute(fg, "baseline", f.baseline);
    result.set_attribute(fg, "noise", f.noise);
    result.write_vector(fg + "/peak_deg", f.peak_deg, "deg");
    result.write_vector(fg + "/peak_height", f.peak_height, "m");
    result.write_vector(fg + "/segment_start_deg", std::vector<double>(f.segment_start_deg.begin(), f.segment_start_deg.end()), "deg");
    result.write_vector(fg + "/segment_end_deg", std::vector<double>(f.segment_end_deg.begin(), f.segment_end_deg.end()), "deg");
    if (print) {
      if (f.found)
        std::printf("  lifter %u signature (revolutions from %d, %d used): toe %.1f deg, shoulder %.1f deg, largest "
                    "peak %.1f deg (%.3f mm), peak spacing %.1f deg\n",
                    r.lifter, first, defl.revolutions_used, f.toe_deg, f.shoulder_deg, f.largest_peak_deg,
                    1e3 * f.largest_peak_height, f.peak_spacing_deg);
      else
        std::printf("  lifter %u signature: no features (%s)\n", r.lifter, f.message.c_str());
    }
  }

  result.write_vector("/liner_stress/time", d.stress_time, "s");
  result.write_vector("/liner_stress/max_von_mises", d.max_von_mises, "Pa");
  result.write_vector("/liner_stress/revolution_max_von_mises", d.revolution_max_von_mises, "Pa");
  const structure::StressSummary peak = d.model->stress_maxima();
  result.set_attribute("/liner_stress", "steady_max_von_mises_Pa", peak.max_von_mises);
  result.set_attribute("/liner_stress", "steady_max_von_mises_at_x", peak.max_von_mises_at[0]);
  result.set_attribute("/liner_stress", "steady_max_von_mises_at_y", peak.max_von_mises_at[1]);
  for (std::size_t i = 0; i < d.probes.size(); ++i) {
    const StressProbe& q = d.probes[i];
    const std::string g = "/liner_stress/points/point_" + std::to_string(i);
    result.write_vector(g + "/von_mises", q.von_mises, "Pa");
    result.write_vector(g + "/pressure", q.pressure, "Pa");
    result.write_vector(g + "/strain", q.strain, "1");
    result.write_vector(g + "/position", std::vector<double>{q.point[0], q.point[1], q.point[2]}, "m");
  }

  // Wear per contact-surface triangle, over the time at full speed.
  const std::size_t nt = d.wall.triangle_count();
  std::vector<double> centroid, pressure(nt), shear(nt), archard(nt);
  for (const auto& x : d.triangles.centroid)
    centroid.insert(centroid.end(), x.begin(), x.end());
  auto at = [](const std::vector<double>& w, std::size_t t) { return t < w.size() ? w[t] : 0.0; };
  const double T = std::max(steady_duration, 1e-300);
  for (std::size_t t = 0; t < nt; ++t) {
    pressure[t] = at(d.wear.normal_impulse, t) / (d.triangles.area[t] * T);
    shear[t] = at(d.wear.shear_impulse, t) / (d.triangles.area[t] * T);
    archard[t] = d.c.coupling.wear.archard_specific_wear_rate * at(d.wear.sliding_load, t);
  }
  result.write_matrix("/wear/centroid", nt, 3, centroid, "m");
  result.write_vector("/wear/area", d.triangles.area, "m^2");
  result.write_vector("/wear/part", std::vector<double>(d.triangles.part.begin(), d.triangles.part.end()), "1");
  result.write_vector("/wear/lifter", std::vector<double>(d.triangles.lifter.begin(), d.triangles.lifter.end()), "1");
  result.write_vector("/wear/pitch_coordinate", d.triangles.pitch_coordinate, "m");
  auto full = [nt](const std::vector<double>& w) {
    std::vector<double> out(w);
    out.resize(nt, 0.0);
    return out;
  };
  result.write_vector("/wear/normal_impulse", full(d.wear.normal_impulse), "N s");
  result.write_vector("/wear/shear_impulse", full(d.wear.shear_impulse), "N s");
  result.write_vector("/wear/normal_work", full(d.wear.normal_work), "J");
  result.write_vector("/wear/shear_work", full(d.wear.shear_work), "J");
  result.write_vector("/wear/normal_dissipation", full(d.wear.normal_dissipation), "J");
  result.write_vector("/wear/shear_dissipation", full(d.wear.shear_dissipation), "J");
  result.write_vector("/wear/impact_excess_energy", full(d.wear.impact_excess_energy), "J");
  result.write_vector("/wear/impact_angle_energy", full(d.wear.impact_angle_energy), "J");
  result.write_vector("/wear/impact_count", full(d.wear.impact_count), "1");
  result.write_vector("/wear/sliding_load", full(d.wear.sliding_load), "N m");
  result.write_vector("/wear/behind_face_steps", full(d.wear.behind_face_steps), "1");
  result.write_vector("/wear/archard_volume", archard, "m^3");
  result.write_vector("/wear/mean_pressure", pressure, "Pa");
  result.write_vector("/wear/mean_shear_stress", shear, "Pa");
  result.set_attribute("/wear", "duration_s", steady_duration);
  result.set_attribute("/wear", "archard_specific_wear_rate", d.c.coupling.wear.archard_specific_wear_rate);
  result.set_attribute("/wear", "impact_speed_threshold", d.c.coupling.wear.impact_speed_threshold);
  result.set_attribute("/wear", "peak_impact_angle_deg", d.c.coupling.wear.peak_impact_angle_deg);
  result.set_attribute("/wear", "pitch_length_m", d.triangles.pitch_length);
  result.set_attribute("/wear", "part_names",
                       std::string("plate,leading_side,leading_chamfer,top,trailing_chamfer,trailing_side,fillet"));
  result.set_attribute("/wear", "slice", std::string("per slice; the Mill's Length, not scaled"));
}

LinerCoupler::SignatureSummary LinerCoupler::signature_summary() const {
  SignatureSummary s;
  const Impl& d = *impl_;
  if (d.lifters.empty())
    return s;
  const LifterRecord& r = d.lifters.front();
  const int first = d.first_steady_revolution(r);
  const AngleProfile defl = r.deflection_bins.profile(first);
  const AngleProfile force = r.force_bins.profile(first);
  std::vector<double> load(defl.mean.size());
  for (std::size_t i = 0; i < load.size(); ++i)
    load[i] = -defl.mean[i];
  const SignatureFeatures f = extract_signature_features(defl.angle_deg, load);
  s.found = f.found;
  s.toe_deg = f.toe_deg;
  s.shoulder_deg = f.shoulder_deg;
  s.largest_peak_deg = f.largest_peak_deg;
  s.peak_spacing_deg = f.peak_spacing_deg;
  for (double x : force.mean)
    if (std::isfinite(x))
      s.peak_contact_force = std::max(s.peak_contact_force, x);
  for (double x : load)
    if (std::isfinite(x))
      s.peak_deflection = std::max(s.peak_deflection, x);
  return s;
}

}  // namespace tumbler::coupling
