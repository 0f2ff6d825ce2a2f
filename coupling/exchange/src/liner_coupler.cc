#include "tumbler/coupling/exchange/liner_coupler.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

#include "tumbler/coupling/case/case_error.h"
#include "tumbler/coupling/case/liner_mesh.h"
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
  pulp_exchanges_left_ = exchanges;
}

void LinerCoupler::exchange(charge::ChargeSolver& solver, double omega, double omega_dot) {
  auto t0 = Clock::now();
  const std::size_t nv = wall_.vertex_count();
  charge_wall_state(positions_, velocities_);
  solver.set_wall_vertices(positions_, velocities_);
  const double angle0 = solver.shell_angle();
  timers_.exchange += seconds_since(t0);

  t0 = Clock::now();
  solver.advance(plan_.charge_steps_per_exchange);
  timers_.charge += seconds_since(t0);

  t0 = Clock::now();
  impulse_ = solver.take_vertex_impulse();
  last_ = ExchangeImpulse{};
  for (std::size_t i = 0; i < nv; ++i) {
    last_.given_by_charge[0] += impulse_[i].x;
    last_.given_by_charge[1] += impulse_[i].y;
    last_.given_by_charge[2] += impulse_[i].z;
  }
  if (pulp_exchanges_left_ > 0) {
    for (std::size_t i = 0; i < nv; ++i) {
      impulse_[i] += pulp_impulse_[i];
      last_.given_by_pulp[0] += pulp_impulse_[i].x;
      last_.given_by_pulp[1] += pulp_impulse_[i].y;
      last_.given_by_pulp[2] += pulp_impulse_[i].z;
    }
    --pulp_exchanges_left_;
  }
  const double duration = plan_.structure_time_step;
  forces_.resize(3 * nv);
  for (std::size_t i = 0; i < nv; ++i) {
    forces_[3 * i] = impulse_[i].x / duration;
    forces_[3 * i + 1] = impulse_[i].y / duration;
    forces_[3 * i + 2] = impulse_[i].z / duration;
    for (int k = 0; k < 3; ++k)
      last_.received_by_liner[k] += forces_[3 * i + k] * duration;
  }
  liner_->set_surface_forces(forces_);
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

LinerEnergy LinerCoupler::energy() const {
  const structure::EnergyReport e = liner_->energies();
  return {e.kinetic + e.strain, e.external_work, e.damping_dissipation, e.body_force_work};
}

}  // namespace tumbler::coupling::exchange
