#include "tumbler/coupling/exchange/liner_coupler.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

#include "tumbler/coupling/case/case_error.h"
#include "tumbler/coupling/case/liner_mesh.h"
#include "tumbler/coupling/exchange/surface_link.h"
#include "tumbler/structure/explicit/explicit_liner.h"
#include "tumbler/structure/explicit/explicit_liner_measures.h"

namespace tumbler::coupling::exchange {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

meshes::SurfaceMesh surface_of(const structure::ContactSurface& s) {
  meshes::SurfaceMesh m;
  for (const structure::Vector3& x : s.reference_position)
    m.vertices.push_back({x[0], x[1], x[2]});
  m.triangles = s.triangles;
  for (std::uint32_t f : s.triangle_face)
    m.triangle_tag.push_back(std::int32_t(f));
  return m;
}

/// Structure/Backend, auto taking the charge's (Charge/Backend) choice.
execution::Backend liner_backend(const cases::Case& c) {
  const std::string& choice = c.structure.backend == "auto" ? c.run.backend : c.structure.backend;
  const execution::Backend b =
      cases::chosen_backend(choice, structure::explicit_liner_cuda_available());
  if (b == execution::Backend::cuda && !structure::explicit_liner_cuda_available())
    throw cases::CaseError(c.structure.backend == "auto" ? "Charge/Backend" : "Structure/Backend",
                           "cuda asks for a CUDA device, and this build or machine has none "
                           "(allowed: auto, cpu, cuda)");
  return b;
}

}  // namespace

LinerCoupler::LinerCoupler(const cases::Case& c) : mesh_(cases::build_liner_mesh(c)), case_(c) {
  structure::StructureOptions options = c.structure.options;
  // A periodic charge's ball that leaves the slice at one end comes back at the other: the liner's
  // ends must be one surface, or the ball meets a step where the two ends have deformed apart.
  if (c.structure.axial_automatic && c.mill.periodic)
    options.axial = structure::AxialConstraint::periodic;
  if (c.mill.periodic && options.axial == structure::AxialConstraint::free)
    throw cases::CaseError(
        "Structure/Axial constraint",
        "a periodic charge slice (Mill/Axial boundary = periodic) needs a periodic or "
        "plane-strain liner slice (Structure/Axial constraint = periodic, plane strain or "
        "automatic): free axial faces would let the slice's ends bulge where the periodic "
        "charge has none");
  if (!c.mill.periodic && options.axial == structure::AxialConstraint::periodic)
    throw cases::CaseError(
        "Structure/Axial constraint",
        "a periodic liner slice (Structure/Axial constraint = periodic) needs a periodic charge "
        "(Mill/Axial boundary = periodic): the charge's end walls hold the balls in");
  case_.structure.options.axial = options.axial;
  try {
    liner_ = std::make_unique<structure::ExplicitLiner>(mesh_, c.structure.materials, options,
                                                        liner_backend(c));
  } catch (const std::invalid_argument& e) {
    // The periodic ties' own checks (faces that do not match node for node, several ranks).
    const std::string what = e.what();
    if (what.find("Axial constraint = periodic") == std::string::npos)
      throw;
    throw cases::CaseError(
        "Structure/Axial constraint",
        std::string(c.structure.axial_automatic
                        ? "automatic chose periodic (the charge slice is periodic), but "
                        : "") +
            what +
            "; mesh the axial faces alike, or set Structure/Axial constraint = plane strain");
  }
  measures_ = std::make_unique<structure::ExplicitLinerMeasures>(*liner_);
  wall_ = surface_of(liner_->contact_surface());
  link_ = make_surface_link(liner_->backend(), int(wall_.vertex_count()));
  cases::check_surface_matches_charge_wall(wall_, c);
}

LinerCoupler::~LinerCoupler() = default;

std::uint64_t LinerCoupler::dof_count() const {
  return liner_->dof_count();
}
std::uint64_t LinerCoupler::cell_count() const {
  return liner_->cell_count();
}

ExchangePlan LinerCoupler::plan_exchange(const cases::MillModel& model) const {
  return exchange::plan_exchange(case_, model, *liner_);
}

void LinerCoupler::apply(const ExchangePlan& plan, cases::MillModel& mm) {
  plan_ = plan;
  mm.setup.time_step = plan.charge_time_step;
  gravity_ = {mm.setup.gravity.x, mm.setup.gravity.y, mm.setup.gravity.z};
  const double k = plan.contact_stiffness, c = plan.contact_damping;
  // The model's stable mass carries its own hair of margin against round-off in the critical
  // step's closed form (LinerModel::scale_contact_surface_mass), so dt_s is asked for as it is.
  added_mass_ =
      plan.adds_mass() ? liner_->scale_contact_surface_mass(plan.structure_time_step, k, c) : 0.0;
  stable_time_step_ = case_.structure.options.time_step_safety * liner_->critical_time_step(k, c);
  liner_->set_time_step(plan.structure_time_step, k, c);
  const std::size_t liner_vertices = wall_.vertex_count();
  fixed_vertices_.assign(mm.setup.wall_vertex.begin() + std::ptrdiff_t(liner_vertices),
                         mm.setup.wall_vertex.end());
}

void LinerCoupler::charge_wall_state(std::vector<charge::Vec3>& position,
                                     std::vector<charge::Vec3>& velocity) const {
  const std::vector<double> x = liner_->surface_positions();
  const std::vector<double> v = liner_->surface_velocities();
  const std::size_t nv = wall_.vertex_count();
  position.resize(nv + fixed_vertices_.size());
  velocity.assign(position.size(), charge::Vec3{0, 0, 0});
  for (std::size_t i = 0; i < nv; ++i) {
    position[i] = charge::Vec3{charge::real(x[3 * i]), charge::real(x[3 * i + 1]),
                               charge::real(x[3 * i + 2])};
    velocity[i] = charge::Vec3{charge::real(v[3 * i]), charge::real(v[3 * i + 1]),
                               charge::real(v[3 * i + 2])};
  }
  std::copy(fixed_vertices_.begin(), fixed_vertices_.end(), position.begin() + std::ptrdiff_t(nv));
}

void LinerCoupler::set_pulp_impulse(const std::vector<charge::Vec3>& impulse, int exchanges) {
  if (pulp_exchanges_left_ > 0)
    throw std::logic_error("LinerCoupler::set_pulp_impulse: the pulp's last impulse still has " +
                           std::to_string(pulp_exchanges_left_) + " exchange(s) to go");
  if (exchanges < 1 || impulse.size() < wall_.vertex_count())
    throw std::invalid_argument(
        "LinerCoupler::set_pulp_impulse: needs one impulse per contact-surface vertex (" +
        std::to_string(wall_.vertex_count()) + ", given " + std::to_string(impulse.size()) +
        ") over at least one exchange");
  pulp_impulse_.resize(wall_.vertex_count());
  for (std::size_t i = 0; i < pulp_impulse_.size(); ++i)
    pulp_impulse_[i] = impulse[i] * charge::real(1.0 / exchanges);
  link_->set_pulp_share(pulp_impulse_);
  pulp_exchanges_left_ = exchanges;
}

void LinerCoupler::exchange(charge::ChargeSolver& solver, double omega, double omega_dot) {
  auto t0 = Clock::now();
  // The liner's surface to the charge's walls: in place where both live in the same memory,
  // else through the host.
  const bool in_place = solver.backend() == liner_->backend();
  const structure::ExplicitLiner::SurfaceArrays surface = liner_->surface_arrays();
  if (in_place) {
    const charge::ChargeSolver::WallVertexArrays walls = solver.wall_vertex_arrays();
    link_->surface_to_walls(surface, walls.position, walls.velocity);
    solver.wall_vertices_written();
  } else {
    charge_wall_state(positions_, velocities_);
    solver.set_wall_vertices(positions_, velocities_);
  }
  const double angle0 = solver.shell_angle();
  timers_.exchange += seconds_since(t0);

  t0 = Clock::now();
  solver.advance(plan_.charge_steps_per_exchange);
  timers_.charge += seconds_since(t0);

  t0 = Clock::now();
  last_with_pulp_ = pulp_exchanges_left_ > 0;
  if (last_with_pulp_)
    --pulp_exchanges_left_;
  const double duration = plan_.structure_time_step;
  if (in_place) {
    solver.flush_vertex_impulse();
    link_->impulses_to_surface(solver.wall_vertex_arrays().impulse, last_with_pulp_, duration,
                               surface);
  } else {
    link_->host_impulses_to_surface(solver.take_vertex_impulse(), last_with_pulp_, duration,
                                    surface);
  }
  liner_->surface_forces_written();
  ++exchanges_since_take_;
  timers_.exchange += seconds_since(t0);

  t0 = Clock::now();
  structure::FrameState frame;
  frame.omega = omega;
  frame.omega_dot = omega_dot;
  frame.gravity = gravity_;
  frame.angle = angle0;
  liner_->set_frame(frame);
  liner_->step();
  timers_.structure += seconds_since(t0);
}

ExchangeImpulse LinerCoupler::last_exchange() const {
  ExchangeImpulse out;
  const std::vector<charge::Vec3> j = link_->last_charge_impulse();
  for (const charge::Vec3& v : j) {
    out.given_by_charge[0] += v.x;
    out.given_by_charge[1] += v.y;
    out.given_by_charge[2] += v.z;
  }
  if (last_with_pulp_)
    for (const charge::Vec3& v : pulp_impulse_) {
      out.given_by_pulp[0] += v.x;
      out.given_by_pulp[1] += v.y;
      out.given_by_pulp[2] += v.z;
    }
  const std::vector<double>& f = liner_->surface_forces();
  const double duration = plan_.structure_time_step;
  for (std::size_t i = 0; i < f.size(); ++i)
    out.received_by_liner[i % 3] += f[i] * duration;
  return out;
}

LinerCouplerState LinerCoupler::save_state() const {
  LinerCouplerState s;
  s.liner = liner_->save_state();
  s.pulp_share = pulp_impulse_;
  s.pulp_exchanges_left = pulp_exchanges_left_;
  s.last_with_pulp = last_with_pulp_;
  s.exchanges_since_take = exchanges_since_take_;
  s.sensor_impulse = link_->sensor_impulse();
  s.last_charge_impulse = link_->last_charge_impulse();
  return s;
}

void LinerCoupler::restore_state(const LinerCouplerState& s) {
  const std::size_t nv = wall_.vertex_count();
  if (!s.pulp_share.empty() && s.pulp_share.size() != nv)
    throw std::invalid_argument("LinerCoupler::restore_state: the pulp's share on " +
                                std::to_string(s.pulp_share.size()) + " vertices for " +
                                std::to_string(nv));
  liner_->restore_state(s.liner);
  link_->set_state(s.sensor_impulse, s.last_charge_impulse);
  pulp_impulse_ = s.pulp_share;
  if (!pulp_impulse_.empty())
    link_->set_pulp_share(pulp_impulse_);
  pulp_exchanges_left_ = s.pulp_exchanges_left;
  last_with_pulp_ = s.last_with_pulp;
  exchanges_since_take_ = s.exchanges_since_take;
}

std::vector<double> LinerCoupler::take_sensor_impulse(double* duration) {
  *duration = double(exchanges_since_take_) * plan_.structure_time_step;
  exchanges_since_take_ = 0;
  return link_->take_sensor_impulse();
}

LinerEnergy LinerCoupler::energy() const {
  const structure::EnergyReport e = liner_->energies();
  return {e.kinetic + e.strain, e.external_work, e.damping_dissipation, e.body_force_work};
}

}  // namespace tumbler::coupling::exchange
