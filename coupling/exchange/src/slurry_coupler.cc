#include "tumbler/coupling/exchange/slurry_coupler.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "tumbler/charge/sph_kernel.h"
#include "tumbler/coupling/case/case_error.h"
#include "tumbler/coupling/exchange/liner_coupler.h"

namespace tumbler::coupling::exchange {
namespace {

using charge::real;
using charge::Vec3;

/// A uniform number in [0, 1) from an index (splitmix64): the fill's draws, the same on every run.
double uniform_of(std::uint64_t k) {
  std::uint64_t z = k + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return double(z >> 11) * (1.0 / 9007199254740992.0);
}

double largest_ball_diameter(const cases::MillCase& c) {
  double d = 0;
  for (const auto& k : c.classes)
    d = std::max(d, k.diameter);
  return d;
}

}  // namespace

SlurryCoupler::SlurryCoupler(const cases::Case& c,
                             const cases::MillModel& m,
                             charge::Backend backend,
                             LinerCoupler* liner)
    : case_(c), model_(m), backend_(backend), liner_(liner) {
  const cases::SlurryCase& s = c.slurry;
  const double d = largest_ball_diameter(c.mill), L = c.mill.slice_length;
  porosity_length_ = s.porosity_length > 0 ? s.porosity_length
                                           : (c.mill.periodic ? std::min(2 * d, L / 4) : 2 * d);
  if (porosity_length_ < d)
    throw cases::CaseError(
        "Slurry/Porosity length",
        fmt::format(
            "{:.4g} m is less than the largest ball's diameter, {:.4g} m: the pulp's "
            "voidage would follow single balls. A periodic slice holds a porosity length "
            "of at most a quarter of its length; allowed: at least {:.4g} m, with Mill/Length "
            "at least {:.4g} m",
            porosity_length_, d, d, 4 * d));
  if (c.mill.periodic && 4 * porosity_length_ > L * (1 + 1e-12))
    throw cases::CaseError("Slurry/Porosity length",
                           fmt::format("{:.4g} m: its support spans more than half of the "
                                       "{:.4g} m slice; allowed: up to {:.4g} m",
                                       porosity_length_, L, L / 4));
  one_way_ = s.coupling == "one-way porous";
  double per_diameter = 0, fractions = 0;  // Sauter's mean: sum w / sum (w / d) by mass
  for (const auto& k : c.mill.classes) {
    per_diameter += k.mass_fraction / k.diameter;
    fractions += k.mass_fraction;
  }
  sauter_diameter_ = per_diameter > 0 ? fractions / per_diameter : d;
  target_volume_ = s.void_filling * c.mill.filling * m.mill_volume * c.mill.bed_porosity;
  const double room = m.mill_volume * (1 - c.mill.filling * (1 - c.mill.bed_porosity));
  if (target_volume_ > 0.9 * room)
    throw cases::CaseError(
        "Slurry/Void filling",
        fmt::format("{:.3g}: the pulp's {:.4g} m^3 would fill more than 90% of the room beside "
                    "the charge ({:.4g} m^3); allowed: up to {:.3g}",
                    s.void_filling, target_volume_, room,
                    0.9 * room / (c.mill.filling * m.mill_volume * c.mill.bed_porosity)));
  // The sound speed and the fluid's step, checked before the charge settles.
  const double least_c0 = 10 * m.impact_speed;
  if (s.sound_speed > 0 && s.sound_speed < least_c0 * (1 - 1e-12))
    throw cases::CaseError(
        "Slurry/Sound speed",
        fmt::format("{:.4g} m/s is below ten times the pulp's largest speed, the charge's impact "
                    "speed {:.4g} m/s (its density would move by more than 1%); allowed: at "
                    "least {:.4g} m/s, or 0 for that",
                    s.sound_speed, m.impact_speed, least_c0));
  fluid_step_quanta(charge::sph_time_step(fluid_parameters()));
}

SlurryCoupler::~SlurryCoupler() = default;

double SlurryCoupler::particle_volume() const {
  return std::pow(case_.slurry.particle_spacing, 3);
}

double SlurryCoupler::volume() const {
  return fluid_ ? fluid_->fluid_count() * particle_volume() : 0.0;
}

charge::SphFluidSetup SlurryCoupler::fluid_parameters() const {
  const cases::SlurryCase& s = case_.slurry;
  const cases::MillCase& mill = case_.mill;
  const double dp = s.particle_spacing, R = mill.profile.liner_radius, L = mill.slice_length;
  charge::SphFluidSetup f;
  f.particle_spacing = dp;
  f.smoothing_ratio = s.smoothing_ratio;
  f.rest_density = s.pulp_density;
  f.viscosity = s.viscosity;
  f.flow_index = s.flow_index;
  f.yield_stress = s.yield_stress;
  f.max_viscosity = std::max(1e3, 10 * s.viscosity);
  f.artificial_viscosity = s.artificial_viscosity;
  f.drag_law = s.drag_law == "ergun wen-yu" ? charge::FluidDragLaw::ergun_wen_yu
                                            : charge::FluidDragLaw::di_felice;
  f.porosity_length = porosity_length_;
  // The pulp is thrown as the balls are: its largest speed is the charge's impact speed (the
  // shell's speed and a free fall over the diameter, or Charge/Impact speed).
  f.max_flow_speed = model_.impact_speed;
  f.sound_speed = s.sound_speed > 0 ? s.sound_speed
                                    : 10 * std::max(model_.impact_speed, std::sqrt(9.81 * 2 * R));
  f.gravity = model_.setup.gravity;
  const double margin = 4 * dp;
  f.domain_min = Vec3{real(-R - margin), real(-R - margin), real(mill.periodic ? 0 : -margin)};
  f.domain_max = Vec3{real(R + margin), real(R + margin), real(mill.periodic ? L : L + margin)};
  f.periodic[2] = mill.periodic;
  f.wall_lattice_origin = Vec3{real(-R + dp / 2), real(-R + dp / 2), real(dp / 2)};
  return f;
}

int SlurryCoupler::fluid_step_quanta(const charge::SphTimeStep& limits) const {
  // The fluid's step: a whole number of the charge's, and with a deformable liner of its
  // exchanges (each of which takes an equal share of the fluid's impulse on the liner).
  const double dt_c = model_.setup.time_step;
  const int quantum = liner_ ? liner_->plan().charge_steps_per_exchange : 1;
  const int quanta = int(std::floor(limits.chosen / (quantum * dt_c)));
  if (quanta < 1)
    throw cases::CaseError(
        "Slurry/Particle spacing",
        fmt::format("{:.4g} m: the pulp's stable step {:.3e} s is below the {} {:.3e} s; "
                    "allowed: a larger spacing or a smaller Slurry/Sound speed",
                    case_.slurry.particle_spacing, limits.chosen,
                    liner_ ? "liner's exchange step (Coupling)" : "charge's step", quantum * dt_c));
  return quanta;
}

void SlurryCoupler::fill(const charge::ChargeSolver& charge) {
  const cases::SlurryCase& s = case_.slurry;
  const cases::MillCase& mill = case_.mill;
  const double dp = s.particle_spacing, R = mill.profile.liner_radius, L = mill.slice_length;
  const double theta = charge.shell_angle(), ct = std::cos(theta), st = std::sin(theta);
  const charge::ParticleSnapshot balls = charge.snapshot();

  // The balls binned in columns of the porosity kernel's support, for the voidage at each point.
  const charge::WendlandKernel w = charge::WendlandKernel::with_smoothing_length(porosity_length_);
  const double cell = 2 * porosity_length_;
  const int nc = std::max(1, int(std::ceil(2 * R / cell)));
  std::vector<std::vector<int>> column(std::size_t(nc) * nc);
  auto column_of = [&](double x) { return std::clamp(int(std::floor((x + R) / cell)), 0, nc - 1); };
  for (std::size_t b = 0; b < balls.position.size(); ++b)
    column[std::size_t(column_of(balls.position[b].y)) * nc + column_of(balls.position[b].x)]
        .push_back(int(b));
  auto voidage_at = [&](const Vec3& x) {
    double solid = 0;
    const int cx = column_of(x.x), cy = column_of(x.y);
    for (int j = std::max(0, cy - 1); j <= std::min(nc - 1, cy + 1); ++j)
      for (int i = std::max(0, cx - 1); i <= std::min(nc - 1, cx + 1); ++i)
        for (int b : column[std::size_t(j) * nc + i]) {
          Vec3 r = x - balls.position[std::size_t(b)];
          if (mill.periodic)
            r.z -= real(L * std::round(double(r.z) / L));
          const double rb = balls.radius[std::size_t(b)];
          solid += 4.18879020478639 * rb * rb * rb * w.value(charge::norm2(r));
        }
    return 1 - solid;
  };

  // The mill's lattice points clear of the liner, lowest first.
  struct Point {
    Vec3 x;
    std::uint64_t k;
  };
  std::vector<Point> points;
  const int n = int(std::floor(2 * R / dp)), nz = std::max(1, int(std::floor(L / dp + 1e-9)));
  std::uint64_t k = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      for (int l = 0; l < nz; ++l, ++k) {
        const double x = -R + (i + 0.5) * dp, y = -R + (j + 0.5) * dp, z = (l + 0.5) * dp;
        const double xs = ct * x + st * y, ys = -st * x + ct * y;  // the shell frame
        if (!cases::inside_polygon(model_.outline.points, xs, ys) ||
            cases::distance_to_polygon(model_.outline.points, xs, ys) < dp / 2)
          continue;
        if (!mill.periodic && (z < dp / 2 || z > L - dp / 2))
          continue;
        points.push_back({Vec3{real(x), real(y), real(z)}, k});
      }
  // (already lowest first: j runs up)
  charge::SphFluidSetup f = fluid_parameters();
  const double volume_each = dp * dp * dp;
  for (const Point& p : points) {
    if (double(f.position.size()) * volume_each >= target_volume_)
      break;
    if (uniform_of(p.k ^ (std::uint64_t(mill.seed) << 32)) < voidage_at(p.x))
      f.position.push_back(p.x);
  }
  if (double(f.position.size()) * volume_each < target_volume_ * (1 - 1e-9))
    throw cases::CaseError(
        "Slurry/Void filling",
        fmt::format("{:.3g}: the pulp's {:.4g} m^3 do not fit in the mill's slice beside the "
                    "charge ({:.4g} m^3 placed); allowed: less",
                    s.void_filling, target_volume_, double(f.position.size()) * volume_each));

  std::vector<Vec3> wall_velocity;
  walls_at(theta, 0.0, f.wall_vertex, wall_velocity);
  f.wall_triangle = wall_triangles();
  const int quanta = fluid_step_quanta(charge::sph_time_step(f));
  const int quantum = liner_ ? liner_->plan().charge_steps_per_exchange : 1;
  steps_per_fluid_step_ = quanta * quantum;
  exchanges_per_fluid_step_ = liner_ ? quanta : 0;
  f.time_step = steps_per_fluid_step_ * model_.setup.time_step;
  try {
    fluid_ = charge::make_sph_fluid(f, backend_);
  } catch (const std::invalid_argument& e) {
    throw cases::CaseError("Slurry/Model", e.what());
  }
  pending_ = 0;
  if (one_way_)
    refresh_porous_field(charge, true);
}

void SlurryCoupler::refresh_porous_field(const charge::ChargeSolver& charge, bool first) {
  const int nr = case_.run.radial_bins, na = case_.run.angular_bins;
  const double R = case_.mill.profile.liner_radius, L = case_.mill.slice_length;
  const std::size_t cells = std::size_t(nr) * std::size_t(na);
  std::vector<double> volume(cells, 0.0), momentum(3 * cells, 0.0);
  const charge::ParticleSnapshot balls = charge.snapshot();
  for (std::size_t b = 0; b < balls.position.size(); ++b) {
    real at_r, at_a;
    charge::sph_porous_cell(balls.position[b].x, balls.position[b].y, real(R), nr, na, at_r, at_a);
    const int i = std::min(nr - 1, int(at_r)), j = std::min(na - 1, int(at_a));
    const std::size_t c = std::size_t(i) * na + std::size_t(j);
    const double rb = balls.radius[b], v = 4.18879020478639 * rb * rb * rb;
    const Vec3 u = balls.velocity_now[b];
    volume[c] += v;
    momentum[3 * c] += v * u.x;
    momentum[3 * c + 1] += v * u.y;
    momentum[3 * c + 2] += v * u.z;
  }
  for (int i = 0; i < nr; ++i) {
    const double r0 = R * i / nr, r1 = R * (i + 1) / nr;
    const double cell_volume = M_PI * (r1 * r1 - r0 * r0) / na * L;
    for (int j = 0; j < na; ++j) {
      const std::size_t c = std::size_t(i) * na + std::size_t(j);
      volume[c] /= cell_volume;
      for (int a = 0; a < 3; ++a)
        momentum[3 * c + a] /= cell_volume;
    }
  }
  const double now = charge.time();
  const double weight =
      first ? 1.0
            : std::min(1.0, (now - porous_refreshed_at_) / case_.slurry.porous_averaging_time);
  if (first) {
    porous_fraction_ = volume;
    porous_momentum_ = momentum;
  } else {
    for (std::size_t c = 0; c < cells; ++c)
      porous_fraction_[c] += weight * (volume[c] - porous_fraction_[c]);
    for (std::size_t k = 0; k < 3 * cells; ++k)
      porous_momentum_[k] += weight * (momentum[k] - porous_momentum_[k]);
  }
  porous_refreshed_at_ = now;
  charge::SphPorousField f;
  f.radial = nr;
  f.angular = na;
  f.outer_radius = R;
  f.diameter = sauter_diameter_;
  f.solid_fraction.resize(cells);
  f.solid_velocity.resize(cells);
  for (std::size_t c = 0; c < cells; ++c) {
    const double phi = porous_fraction_[c];
    // A cell's solid fraction from the balls' centres in it: a cell narrower than a ball can
    // count more than it holds; the fluid floors the voidage at its packed bed's anyway.
    f.solid_fraction[c] = real(std::min(phi, 0.99));
    f.solid_velocity[c] =
        phi > 0 ? Vec3{real(porous_momentum_[3 * c] / phi), real(porous_momentum_[3 * c + 1] / phi),
                       real(porous_momentum_[3 * c + 2] / phi)}
                : Vec3{0, 0, 0};
  }
  fluid_->set_porous_field(f);
}

std::vector<int> SlurryCoupler::wall_triangles() const {
  std::vector<int> t;
  for (const auto& tri : model_.walls.triangles)
    for (int a = 0; a < 3; ++a)
      t.push_back(int(tri[std::size_t(a)]));
  return t;
}

SlurryCouplerState SlurryCoupler::save_state() const {
  SlurryCouplerState st;
  st.filled = filled();
  if (fluid_)
    st.fluid = fluid_->save_state();
  st.steps_per_fluid_step = steps_per_fluid_step_;
  st.exchanges_per_fluid_step = exchanges_per_fluid_step_;
  st.pending = pending_;
  st.torque_time = torque_time_;
  st.torque_sum = torque_sum_;
  st.record = record_;
  st.porous_fraction = porous_fraction_;
  st.porous_momentum = porous_momentum_;
  st.porous_refreshed_at = porous_refreshed_at_;
  return st;
}

void SlurryCoupler::restore_state(const SlurryCouplerState& st) {
  fluid_.reset();
  if (st.filled) {
    // The fluid's step is a whole number of the charge's (and of the liner's exchanges): the
    // state's must be this case's.
    const int quantum = liner_ ? liner_->plan().charge_steps_per_exchange : 1;
    const double dt_f = st.steps_per_fluid_step * model_.setup.time_step;
    if (st.steps_per_fluid_step < 1 || st.steps_per_fluid_step % quantum != 0 ||
        st.exchanges_per_fluid_step != (liner_ ? st.steps_per_fluid_step / quantum : 0) ||
        std::abs(st.fluid.step.chosen - dt_f) > 1e-12 * dt_f || st.pending < 0 ||
        st.pending >= st.steps_per_fluid_step)
      throw std::invalid_argument(fmt::format(
          "the slurry's step of {} charge steps ({:.4e} s, {} under way) is not this case's "
          "(charge step {:.4e} s, {} per exchange)",
          st.steps_per_fluid_step, st.fluid.step.chosen, st.pending, model_.setup.time_step,
          quantum));
    const std::size_t cells = std::size_t(case_.run.radial_bins) * case_.run.angular_bins;
    if (one_way_ != (st.fluid.porous.radial > 0) ||
        (one_way_ &&
         (st.porous_fraction.size() != cells || st.porous_momentum.size() != 3 * cells)))
      throw std::invalid_argument(
          std::string("the slurry's coupling is not this case's (Slurry/Coupling = ") +
          case_.slurry.coupling + " on " + std::to_string(case_.run.radial_bins) + " x " +
          std::to_string(case_.run.angular_bins) + " cells)");
    charge::SphFluidSetup f = fluid_parameters();
    f.wall_triangle = wall_triangles();
    fluid_ = charge::restore_sph_fluid(f, st.fluid, backend_);
  }
  steps_per_fluid_step_ = st.steps_per_fluid_step;
  exchanges_per_fluid_step_ = st.exchanges_per_fluid_step;
  pending_ = st.pending;
  torque_time_ = st.torque_time;
  torque_sum_ = st.torque_sum;
  record_ = st.record;
  porous_fraction_ = st.porous_fraction;
  porous_momentum_ = st.porous_momentum;
  porous_refreshed_at_ = st.porous_refreshed_at;
}

void SlurryCoupler::walls_at(double theta,
                             double omega,
                             std::vector<Vec3>& x,
                             std::vector<Vec3>& v) const {
  const double ct = std::cos(theta), st = std::sin(theta);
  x.clear();
  v.clear();
  if (liner_) {  // the liner's surface as it is now, shell frame, and its velocity in that frame
    liner_->charge_wall_state(x, v);
  } else {
    for (const auto& p : model_.walls.vertices)
      x.push_back(Vec3{real(p[0]), real(p[1]), real(p[2])});
    v.assign(x.size(), Vec3{0, 0, 0});
  }
  for (std::size_t i = 0; i < x.size(); ++i) {  // to the inertial frame
    const double xs = x[i].x, ys = x[i].y, us = v[i].x, vs = v[i].y;
    const double xi = ct * xs - st * ys, yi = st * xs + ct * ys;
    x[i] = Vec3{real(xi), real(yi), x[i].z};
    v[i] = Vec3{real(ct * us - st * vs - omega * yi), real(st * us + ct * vs + omega * xi), v[i].z};
  }
}

void SlurryCoupler::exchange(charge::ChargeSolver& charge, double omega) {
  const double dt_f = fluid_->time_step().chosen;
  const double theta = charge.shell_angle() + 0.5 * omega * dt_f;
  walls_at(theta, omega, wall_x_, wall_v_);
  fluid_->set_wall_vertices(wall_x_, wall_v_);
  if (one_way_) {
    if (charge.time() - porous_refreshed_at_ >=
        0.1 * case_.slurry.porous_averaging_time * (1 - 1e-9))
      refresh_porous_field(charge, false);
  } else {
    const charge::ParticleSnapshot balls = charge.snapshot();
    fluid_->set_solid_phase(balls.position, balls.velocity_now, balls.radius);
    charge.set_external_forces(fluid_->solid_phase_forces());
  }
  fluid_->advance(1);
  torque_sum_ += fluid_->wall_load().torque_z * dt_f;
  torque_time_ += dt_f;
  if (liner_) {  // the fluid's impulse over the step, to the shell frame of the step's middle
    std::vector<Vec3> J = fluid_->take_wall_impulse().vertex_force;
    const double ct = std::cos(theta), st = std::sin(theta);
    for (Vec3& j : J)
      j = Vec3{real(ct * j.x + st * j.y), real(-st * j.x + ct * j.y), j.z};
    liner_->set_pulp_impulse(J, exchanges_per_fluid_step_);
  }
}

void SlurryCoupler::advance(charge::ChargeSolver& charge,
                            long long steps,
                            double omega,
                            const std::function<void(long long)>& step_charge) {
  while (steps > 0) {
    if (pending_ == 0) {
      const auto e0 = std::chrono::steady_clock::now();
      exchange(charge, omega);
      wall_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - e0).count();
    }
    const long long k = std::min<long long>(steps, steps_per_fluid_step_ - pending_);
    step_charge(k);
    pending_ = int((pending_ + k) % steps_per_fluid_step_);
    steps -= k;
  }
}

double SlurryCoupler::take_mean_torque(double time, double omega) {
  const double t = torque_time_ > 0 ? torque_sum_ / torque_time_ : 0.0;
  torque_sum_ = torque_time_ = 0;
  if (fluid_) {
    record_.time.push_back(time);
    record_.torque.push_back(t);
    record_.power.push_back(-t * omega);
    record_.max_speed.push_back(fluid_->max_speed());
  }
  return t;
}

std::string SlurryCoupler::description() const {
  if (!fluid_)
    return "";
  const charge::SphTimeStep& t = fluid_->time_step();
  return fmt::format(
      "slurry: {} SPH particles ({:.4g} m^3, {:.3g} of the bed's voids) and {} wall particles, "
      "dp {:.3g} m, h {:.3g} m, c0 {:.3g} m/s, step {:.3e} s = {} charge steps (stable {:.3e} s: "
      "acoustic {:.3e}, force {:.3e}, viscous {:.3e}), porosity length {:.3g} m, {}",
      fluid_->fluid_count(), volume(), case_.slurry.void_filling, fluid_->wall_particle_count(),
      case_.slurry.particle_spacing, case_.slurry.smoothing_ratio * case_.slurry.particle_spacing,
      t.sound_speed, t.chosen, steps_per_fluid_step_, std::min({t.acoustic, t.force, t.viscous}),
      t.acoustic, t.force, t.viscous, porosity_length_,
      one_way_ ? fmt::format("one-way through the charge averaged over {:.3g} s (Sauter diameter "
                             "{:.3g} m)",
                             case_.slurry.porous_averaging_time, sauter_diameter_)
               : std::string("two-way with the balls"));
}

}  // namespace tumbler::coupling::exchange
