#pragma once
/// @file sph_core.h
/// The SPH time loop, written once over an execution policy `Exec` (cpu_execution.h,
/// cuda_execution.cuh), as the DEM's solver_core.h is. All physics is in sph_step.h.
///
/// A step is velocity Verlet with the density as a second position:
///   v += dt/2 a, x += dt v                             (kick, drift)
///   particles binned by cell; rho += dt drho/dt(x, v)  (the density's drift, with the
///                                                       half-step velocity)
///   p = EOS(rho), wall particles' state, viscosity, a  (the new acceleration)
///   v += dt/2 a                                        (kick)
/// Updating the density from the half-step velocity keeps the exchange between velocity and
/// density (the sound waves) symplectic: kicking both with rates of the same instant lets a
/// still column's acoustic modes grow exponentially.
/// Each particle sums its own pairs in cell order, so a run is the same bit for bit on any
/// thread count; the GPU reproduces it to round-off (test_sph_flows' parity test).
///
/// nvcc's extended-lambda rules shape this file: lambdas capture local copies of views only.

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "tumbler/charge/sph_fluid.h"
#include "tumbler/charge/sph_step.h"
#include "tumbler/execution/host_device.h"
#include "tumbler/execution/sums.h"

namespace tumbler::charge::detail {

/// Checks the setup and fills the parameters of the step (sph_fluid.cc).
SphParameters sph_parameters(const SphFluidSetup& setup, const SphTimeStep& step);

template <class Exec>
class SphCore final : public SphFluid {
 public:
  template <class T>
  using Buffer = typename Exec::template Buffer<T>;

  SphCore(const SphFluidSetup& setup, const SphTimeStep& step, std::vector<SphWallBinding> walls)
      : setup_(setup), step_(step), params_(sph_parameters(setup, step)) {
    fluid_ = int(setup.position.size());
    walls_ = int(walls.size());
    n_ = fluid_ + walls_;
    voidage_.upload(std::vector<real>(std::size_t(std::max(n_, 1)), real(1)));
    coupling_acceleration_.upload(std::vector<Vec3>(std::size_t(std::max(n_, 1)), Vec3{0, 0, 0}));
    keys_.resize(std::size_t(std::max(n_, 1)));
    scratch_vec3_.resize(std::size_t(std::max(n_, 1)));
    scratch_real_.resize(std::size_t(std::max(n_, 1)));
    scratch_int_.resize(std::size_t(std::max(n_, 1)));
    std::vector<int> identity(std::size_t(std::max(n_, 1)));
    for (std::size_t k = 0; k < identity.size(); ++k)
      identity[k] = int(k);
    id_.upload(identity);
    sorted_.resize(std::size_t(std::max(n_, 1)));
    wall_force_.upload(std::vector<Vec3>(std::size_t(std::max(walls_, 1)), Vec3{0, 0, 0}));
    wall_impulse_.upload(std::vector<Vec3>(std::size_t(std::max(walls_, 1)), Vec3{0, 0, 0}));

    std::vector<Vec3> x(n_, Vec3{0, 0, 0}), v(n_, Vec3{0, 0, 0});
    std::vector<real> rho(n_, real(setup.rest_density)), mu(n_, real(setup.viscosity));
    std::copy(setup.position.begin(), setup.position.end(), x.begin());
    if (!setup.velocity.empty())
      std::copy(setup.velocity.begin(), setup.velocity.end(), v.begin());
    if (!setup.density.empty())
      std::copy(setup.density.begin(), setup.density.end(), rho.begin());
    position_.upload(x);
    velocity_.upload(v);
    viscous_velocity_.upload(v);
    acceleration_.upload(std::vector<Vec3>(n_, Vec3{0, 0, 0}));
    density_.upload(rho);
    density_rate_.upload(std::vector<real>(n_, real(0)));
    pressure_.upload(std::vector<real>(n_, real(0)));
    viscosity_.upload(mu);

    triangle_.upload(setup.wall_triangle);
    vertex_.upload(setup.wall_vertex);
    vertex_velocity_.upload(std::vector<Vec3>(setup.wall_vertex.size(), Vec3{0, 0, 0}));
    binding_host_ = std::move(walls);
    binding_.upload(binding_host_);
    setup_grid();
    place_walls();
    bin();
    compute_acceleration();
  }

  // ------------------------------------------------------------------ SphFluid
  void advance(int steps) override {
    for (int s = 0; s < steps; ++s) {
      if (porous_.radial > 0)
        update_porous_resistance();
      book_wall_impulse();
      kick(true);
      bin();
      drift_density();
      compute_acceleration();
      kick(false);
      book_wall_impulse();
      time_ += step_.chosen;
      ++steps_;
    }
  }
  void set_wall_vertices(const std::vector<Vec3>& x, const std::vector<Vec3>& v) override {
    if (x.size() != setup_.wall_vertex.size() || v.size() != setup_.wall_vertex.size())
      throw std::invalid_argument("SphFluid::set_wall_vertices: " + std::to_string(x.size()) +
                                  " positions and " + std::to_string(v.size()) +
                                  " velocities for " + std::to_string(setup_.wall_vertex.size()) +
                                  " wall vertices");
    vertex_.upload(x);
    vertex_velocity_.upload(v);
    place_walls();
  }
  double time() const override { return time_; }
  const SphTimeStep& time_step() const override { return step_; }
  long long steps() const override { return steps_; }
  execution::Backend backend() const override {
    return Exec::on_device ? execution::Backend::cuda : execution::Backend::cpu;
  }
  int fluid_count() const override { return fluid_; }
  int wall_particle_count() const override { return walls_; }

  SphSnapshot snapshot() const override {
    std::vector<Vec3> x, v;
    std::vector<real> rho, p, mu;
    position_.download(x);
    velocity_.download(v);
    density_.download(rho);
    pressure_.download(p);
    viscosity_.download(mu);
    std::vector<int> id;
    id_.download(id);
    SphSnapshot s;
    s.position.resize(std::size_t(fluid_));
    s.velocity.resize(std::size_t(fluid_));
    s.density.resize(std::size_t(fluid_));
    s.pressure.resize(std::size_t(fluid_));
    s.viscosity.resize(std::size_t(fluid_));
    for (int k = 0; k < fluid_; ++k) {  // back to the setup's order
      const std::size_t i = std::size_t(id[std::size_t(k)]);
      s.position[i] = x[std::size_t(k)];
      s.velocity[i] = v[std::size_t(k)];
      s.density[i] = rho[std::size_t(k)];
      s.pressure[i] = p[std::size_t(k)];
      s.viscosity[i] = mu[std::size_t(k)];
    }
    s.wall_position.assign(x.begin() + fluid_, x.begin() + n_);
    s.wall_pressure.assign(p.begin() + fluid_, p.begin() + n_);
    return s;
  }

  SphWallLoad wall_load() const override {
    std::vector<Vec3> f, x;
    wall_force_.download(f);
    position_.download(x);
    SphWallLoad load = on_vertices(f);
    for (int w = 0; w < walls_; ++w) {
      const Vec3 r = x[std::size_t(fluid_ + w)], fw = f[std::size_t(w)];
      load.torque_z += double(r.x * fw.y - r.y * fw.x);
    }
    return load;
  }

  SphWallLoad take_wall_impulse() override {
    std::vector<Vec3> j;
    wall_impulse_.download(j);
    wall_impulse_.upload(std::vector<Vec3>(std::size_t(std::max(walls_, 1)), Vec3{0, 0, 0}));
    return on_vertices(j);
  }

  /// Wall particles' vectors summed onto the wall's vertices by the barycentric weights, and in
  /// total, in wall-particle order on the host: the same sums on every backend.
  SphWallLoad on_vertices(const std::vector<Vec3>& f) const {
    SphWallLoad load;
    load.vertex_force.assign(setup_.wall_vertex.size(), Vec3{0, 0, 0});
    for (int w = 0; w < walls_; ++w) {
      const SphWallBinding& b = binding_host_[std::size_t(w)];
      const int* t = &setup_.wall_triangle[std::size_t(3 * b.triangle)];
      const Vec3 fw = f[std::size_t(w)];
      load.vertex_force[std::size_t(t[0])] += b.w0 * fw;
      load.vertex_force[std::size_t(t[1])] += b.w1 * fw;
      load.vertex_force[std::size_t(t[2])] += b.w2 * fw;
      load.total_force += fw;
    }
    return load;
  }

  /// Half a step's impulse of the fluid on each wall particle at the last rates: a step books
  /// dt/2 (F^n + F^(n+1)), the wall's share of the kick-drift-kick momentum update.
  void book_wall_impulse() {
    const Vec3* force = wall_force_.data();
    Vec3* impulse = wall_impulse_.data();
    const real half = real(0.5 * step_.chosen);
    Exec::for_each(walls_, [=] TUMBLER_LAMBDA(int w) { impulse[w] += half * force[w]; });
  }

  void set_solid_phase(const std::vector<Vec3>& position,
                       const std::vector<Vec3>& velocity,
                       const std::vector<real>& radius) override {
    if (velocity.size() != position.size() || radius.size() != position.size())
      throw std::invalid_argument("SphFluid::set_solid_phase: " + std::to_string(position.size()) +
                                  " positions, " + std::to_string(velocity.size()) +
                                  " velocities and " + std::to_string(radius.size()) +
                                  " radii (allowed: one of each per ball)");
    if (position.empty())
      return;
    if (porous_.radial > 0)
      throw std::invalid_argument(
          "SphFluid::set_solid_phase: the fluid flows through a porous field (set_porous_field); "
          "it takes the balls or the field, not both");
    const bool first = balls_ == 0;
    if (first || int(position.size()) != balls_)
      setup_ball_grid(position, radius);
    ball_position_.upload(position);
    ball_velocity_.upload(velocity);
    ball_radius_.upload(radius);
    couple_balls(first);
  }

  void set_porous_field(const SphPorousField& f) override {
    const std::size_t cells =
        std::size_t(std::max(f.radial, 0)) * std::size_t(std::max(f.angular, 0));
    auto need = [](bool ok, const std::string& what) {
      if (!ok)
        throw std::invalid_argument("SphFluid::set_porous_field: " + what);
    };
    need(f.radial >= 1 && f.angular >= 1, std::to_string(f.radial) + " x " +
                                              std::to_string(f.angular) +
                                              " cells (allowed: at least 1 x 1)");
    need(f.solid_fraction.size() == cells && f.solid_velocity.size() == cells,
         std::to_string(f.solid_fraction.size()) + " solid fractions and " +
             std::to_string(f.solid_velocity.size()) + " velocities for " + std::to_string(cells) +
             " cells");
    need(f.outer_radius > 0 && f.diameter > 0, "outer_radius and diameter must be above 0 m");
    for (real phi : f.solid_fraction)
      need(phi >= 0 && phi < 1,
           "a solid fraction of " + std::to_string(phi) + " (allowed: [0, 1))");
    need(balls_ == 0, "the fluid takes its balls (set_solid_phase); it takes the balls or a field");
    const bool first = porous_.radial == 0;
    upload_porous(f);
    if (first) {  // as the balls' first set: the densities become superficial
      update_porous_resistance();
      const SphParticleView p = view();
      Exec::for_each(fluid_, [=] TUMBLER_LAMBDA(int i) { p.density[i] *= p.voidage[i]; });
      update_pressures();
    }
  }
  void upload_porous(const SphPorousField& f) {
    porous_field_ = f;
    porous_fraction_.upload(f.solid_fraction);
    porous_velocity_.upload(f.solid_velocity);
    porous_ = SphPorousView{porous_fraction_.data(),
                            porous_velocity_.data(),
                            f.radial,
                            f.angular,
                            real(f.outer_radius),
                            real(f.diameter),
                            real(setup_.min_voidage),
                            setup_.drag_law,
                            real(setup_.viscosity)};
  }
  /// Every fluid particle's voidage and resistance from the porous field where it is now.
  void update_porous_resistance() {
    const SphParticleView p = view();
    const SphPorousView f = porous_;
    const real rho0 = params_.eos.rest_density, dt = real(step_.chosen);
    Exec::for_each(fluid_, [=] TUMBLER_LAMBDA(int i) { sph_porous_resistance(i, p, f, rho0, dt); });
  }

  std::vector<Vec3> solid_phase_forces() const override {
    std::vector<Vec3> f;
    if (balls_ == 0)
      return f;
    ball_force_.download(f);
    f.resize(std::size_t(balls_));
    return f;
  }

  /// The balls' cell grid (cells of at least both supports) and the coupling's parameters, from
  /// the first set of balls.
  void setup_ball_grid(const std::vector<Vec3>& position, const std::vector<real>& radius) {
    balls_ = int(position.size());
    double largest = 0;
    for (real r : radius)
      largest = std::max(largest, 2.0 * double(r));
    const double h = params_.kernel.h;
    const double hc =
        setup_.porosity_length > 0 ? setup_.porosity_length : std::max(h, 2 * largest);
    if (hc < largest)
      throw std::invalid_argument("SphFluidSetup.porosity_length = " + std::to_string(hc) +
                                  " m (allowed: at least the largest ball's diameter, " +
                                  std::to_string(largest) + " m)");
    coupling_.solid_kernel = WendlandKernel::with_smoothing_length(hc);
    coupling_.min_voidage = real(setup_.min_voidage);
    coupling_.drag_law = setup_.drag_law;
    coupling_.viscosity = real(setup_.viscosity);
    SphGridView& g = ball_grid_;
    g = grid_;
    g.kinds = 1;
    g.split = 0;
    const double reach = 2 * std::max(h, hc);
    const double lo[3] = {setup_.domain_min.x, setup_.domain_min.y, setup_.domain_min.z};
    const double hi[3] = {setup_.domain_max.x, setup_.domain_max.y, setup_.domain_max.z};
    long long total = 1;
    for (int a = 0; a < 3; ++a) {
      const double length = hi[a] - lo[a];
      g.cells[a] = std::max(1, int(std::floor(length / reach)));
      g.cell_size[a] = real(length / g.cells[a]);
      total *= g.cells[a];
    }
    ball_cell_count_ = int(total);
    // A ball samples the fluid over the coarse kernel's support on the fluid's grid; along a
    // periodic axis the support stays under half the period (one image of each pair).
    ball_fluid_reach_ = 1;
    for (int a = 0; a < 3; ++a) {
      ball_fluid_reach_ =
          std::max(ball_fluid_reach_, int(std::ceil(2 * hc / double(grid_.cell_size[a]))));
      if (grid_.periodic[a] && 4 * hc > double(grid_.period[a]) * (1 + 1e-12))
        throw std::invalid_argument(
            "SphFluidSetup.porosity_length = " + std::to_string(hc) + " m: its support 2 h_c " +
            "spans more than half of a periodic axis of " + std::to_string(grid_.period[a]) +
            " m (allowed: up to a quarter of the period)");
    }
    ball_keys_.resize(std::size_t(balls_));
    ball_sorted_.resize(std::size_t(balls_));
    ball_cell_start_.resize(std::size_t(ball_cell_count_));
    ball_cell_end_.resize(std::size_t(ball_cell_count_));
    ball_force_.upload(std::vector<Vec3>(std::size_t(balls_), Vec3{0, 0, 0}));
    ball_weight_.resize(std::size_t(balls_));
    g.cell_start = ball_cell_start_.data();
    g.cell_end = ball_cell_end_.data();
    g.sorted = ball_sorted_.data();
  }

  /// The voidage at every fluid particle, the fluid's force on every ball and its reaction on the
  /// fluid, from the balls just set and the fluid's present state.
  /// `first`: the balls' first set, which turns each fluid particle's density, until then the
  /// fluid's own rho_f, into the superficial eps rho_f, keeping rho_f.
  void couple_balls(bool first) {
    const SphGridView bg = ball_grid_;
    const Vec3* xb = ball_position_.data();
    int* keys = ball_keys_.data();
    int* sorted = ball_sorted_.data();
    Exec::for_each(balls_, [=] TUMBLER_LAMBDA(int k) {
      keys[k] = sph_cell_index(bg, xb[k]);
      sorted[k] = k;
    });
    Exec::sort_by_key(keys, sorted, balls_, ball_cell_count_);
    mark_cells(keys, balls_, ball_cell_start_.data(), ball_cell_end_.data(), ball_cell_count_);
    update_voidage();
    if (first) {
      const SphParticleView p = view();
      Exec::for_each(fluid_, [=] TUMBLER_LAMBDA(int i) { p.density[i] *= p.voidage[i]; });
      update_pressures();
    }
    update_ball_forces();
    update_coupling_reaction();
  }
  void update_voidage() {
    const SphParticleView p = view();
    const SphBallView b = ball_view();
    const SphGridView bg = ball_grid_;
    const SphCouplingParameters c = coupling_;
    Exec::for_each(fluid_, [=] TUMBLER_LAMBDA(int i) { sph_fluid_voidage(i, p, b, bg, c); });
  }
  void update_ball_forces() {
    const SphParticleView p = view();
    const SphBallView b = ball_view();
    const SphGridView g = grid_;
    const SphParameters s = params_;
    const SphCouplingParameters c = coupling_;
    const int reach = ball_fluid_reach_;
    Exec::for_each(balls_, [=] TUMBLER_LAMBDA(int k) { sph_ball_force(k, p, g, s, b, c, reach); });
  }
  void update_coupling_reaction() {
    const SphParticleView p = view();
    const SphBallView b = ball_view();
    const SphGridView bg = ball_grid_;
    const SphParameters s = params_;
    const SphCouplingParameters c = coupling_;
    Exec::for_each(fluid_, [=] TUMBLER_LAMBDA(int i) {
      p.coupling_acceleration[i] = sph_coupling_reaction(i, p, s, b, bg, c);
    });
  }
  SphBallView ball_view() {
    return SphBallView{ball_position_.data(), ball_velocity_.data(), ball_radius_.data(),
                       ball_force_.data(),    ball_weight_.data(),   balls_};
  }

  double max_speed() const override {
    const Vec3* v = velocity_.data();
    return fluid_ == 0
               ? 0.0
               : Exec::max_of(fluid_, [=] TUMBLER_LAMBDA(int i) { return double(norm(v[i])); });
  }

  Vec3 momentum() const override {
    const Vec3* v = velocity_.data();
    const real m = params_.mass;
    const execution::Sums<3> s = Exec::template sums_of<3>(fluid_, [=] TUMBLER_LAMBDA(int i) {
      return execution::Sums<3>{{double(m * v[i].x), double(m * v[i].y), double(m * v[i].z)}};
    });
    return Vec3{real(s.v[0]), real(s.v[1]), real(s.v[2])};
  }

  // ------------------------------------------------------------------ checkpoints
  SphFluidState save_state() const override {
    SphFluidState st;
    st.time = time_;
    st.steps = steps_;
    st.step = step_;
    st.fluid = fluid_;
    st.wall_binding = binding_host_;
    position_.download(st.position);
    velocity_.download(st.velocity);
    viscous_velocity_.download(st.viscous_velocity);
    acceleration_.download(st.acceleration);
    coupling_acceleration_.download(st.coupling_acceleration);
    density_.download(st.density);
    pressure_.download(st.pressure);
    viscosity_.download(st.viscosity);
    voidage_.download(st.voidage);
    id_.download(st.id);
    vertex_.download(st.wall_vertex);
    vertex_velocity_.download(st.wall_vertex_velocity);
    wall_force_.download(st.wall_force);
    wall_impulse_.download(st.wall_impulse);
    if (balls_ > 0) {
      ball_position_.download(st.ball_position);
      ball_velocity_.download(st.ball_velocity);
      ball_force_.download(st.ball_force);
      ball_radius_.download(st.ball_radius);
      ball_weight_.download(st.ball_weight);
    }
    st.porous = porous_field_;
    // The particle buffers hold the n_ slots exactly; the ids' buffer has an entry for the wall
    // slots too, and the walls' buffers one unused slot when there are no walls.
    st.id.resize(std::size_t(fluid_));
    st.wall_force.resize(std::size_t(walls_));
    st.wall_impulse.resize(std::size_t(walls_));
    return st;
  }

  void restore_state(const SphFluidState& st) override {
    auto need = [](bool ok, const std::string& what) {
      if (!ok)
        throw std::invalid_argument("SphFluid::restore_state: " + what);
    };
    const std::size_t n = std::size_t(n_);
    need(st.fluid == fluid_,
         std::to_string(st.fluid) + " fluid particles for this fluid's " + std::to_string(fluid_));
    need(st.wall_binding.size() == std::size_t(walls_), std::to_string(st.wall_binding.size()) +
                                                            " wall particles for this fluid's " +
                                                            std::to_string(walls_));
    for (std::size_t size :
         {st.position.size(), st.velocity.size(), st.viscous_velocity.size(),
          st.acceleration.size(), st.coupling_acceleration.size(), st.density.size(),
          st.pressure.size(), st.viscosity.size(), st.voidage.size()})
      need(size == n, std::to_string(size) + " values of a particle array for " +
                          std::to_string(n) + " particles");
    need(st.id.size() == std::size_t(fluid_), "the fluid slots' ids do not fit");
    need(st.wall_vertex.size() == setup_.wall_vertex.size() &&
             st.wall_vertex_velocity.size() == setup_.wall_vertex.size(),
         std::to_string(st.wall_vertex.size()) + " wall vertices for this fluid's " +
             std::to_string(setup_.wall_vertex.size()));
    need(st.wall_force.size() == std::size_t(walls_) &&
             st.wall_impulse.size() == std::size_t(walls_),
         "the wall particles' forces do not fit");
    const std::size_t balls = st.ball_position.size();
    need(st.ball_velocity.size() == balls && st.ball_force.size() == balls &&
             st.ball_radius.size() == balls && st.ball_weight.size() == balls,
         "the balls' arrays differ in length");
    need(st.porous.radial == 0 ||
             (st.porous.angular > 0 &&
              st.porous.solid_fraction.size() ==
                  std::size_t(st.porous.radial) * std::size_t(st.porous.angular) &&
              st.porous.solid_velocity.size() == st.porous.solid_fraction.size() && balls == 0),
         "the porous field's cells do not fit");
    time_ = st.time;
    steps_ = st.steps;
    step_ = st.step;
    position_.upload(st.position);
    velocity_.upload(st.velocity);
    viscous_velocity_.upload(st.viscous_velocity);
    acceleration_.upload(st.acceleration);
    coupling_acceleration_.upload(st.coupling_acceleration);
    density_.upload(st.density);
    pressure_.upload(st.pressure);
    viscosity_.upload(st.viscosity);
    voidage_.upload(st.voidage);
    std::vector<int> id = st.id;  // the wall slots keep their own index, as at the start
    for (std::size_t k = id.size(); k < n; ++k)
      id.push_back(int(k));
    id_.upload(id);
    vertex_.upload(st.wall_vertex);
    vertex_velocity_.upload(st.wall_vertex_velocity);
    auto at_least_one = [](std::vector<Vec3> v) {
      v.resize(std::max<std::size_t>(v.size(), 1), Vec3{0, 0, 0});
      return v;
    };
    wall_force_.upload(at_least_one(st.wall_force));
    wall_impulse_.upload(at_least_one(st.wall_impulse));
    if (balls > 0) {
      setup_ball_grid(st.ball_position, st.ball_radius);
      ball_position_.upload(st.ball_position);
      ball_velocity_.upload(st.ball_velocity);
      ball_radius_.upload(st.ball_radius);
      ball_force_.upload(st.ball_force);
      ball_weight_.upload(st.ball_weight);
    }
    if (st.porous.radial > 0)
      upload_porous(st.porous);
    // The cells as the last step binned them: the particles have not moved since.
    bin_cells();
  }

  // ------------------------------------------------------------------ the step
  SphParticleView view() const {
    auto* self = const_cast<SphCore*>(this);
    return SphParticleView{self->position_.data(),
                           self->velocity_.data(),
                           self->viscous_velocity_.data(),
                           self->acceleration_.data(),
                           self->density_.data(),
                           self->pressure_.data(),
                           self->viscosity_.data(),
                           self->voidage_.data(),
                           self->coupling_acceleration_.data(),
                           fluid_,
                           n_};
  }

  /// Half a kick of the velocities, then (drift true) the positions' drift.
  void kick(bool drift) {
    const SphParticleView p = view();
    const real half = real(0.5 * step_.chosen), dt = real(step_.chosen);
    const SphGridView g = grid_;
    Exec::for_each(fluid_, [=] TUMBLER_LAMBDA(int i) {
      p.velocity[i] += half * (p.acceleration[i] + p.coupling_acceleration[i]);
      if (!drift)
        return;
      Vec3 x = p.position[i] + dt * p.velocity[i];
      real* c[3] = {&x.x, &x.y, &x.z};
      const real lo[3] = {g.origin.x, g.origin.y, g.origin.z};
      for (int a = 0; a < 3; ++a)
        if (g.periodic[a]) {
          if (*c[a] < lo[a])
            *c[a] += g.period[a];
          else if (*c[a] >= lo[a] + g.period[a])
            *c[a] -= g.period[a];
        }
      p.position[i] = x;
    });
  }

  /// rho += dt drho/dt at the new positions with the half-step velocities (rates into a
  /// scratch array first: every particle reads its neighbours' old densities).
  void drift_density() {
    const SphParticleView p = view();
    const SphGridView g = grid_;
    const SphParameters s = params_;
    const real dt = real(step_.chosen);
    real* rate = density_rate_.data();
    Exec::for_each(fluid_, [=] TUMBLER_LAMBDA(int i) { rate[i] = sph_density_rate(i, p, g, s); });
    // A density floor of a hundredth of the rest superficial density: an isolated particle of a
    // splash, expanding with nothing to restore it (it carries no tension), stays positive.
    const real floor = real(0.01) * params_.eos.rest_density;
    Exec::for_each(fluid_, [=] TUMBLER_LAMBDA(int i) {
      const real rho = p.density[i] + dt * rate[i];
      const real least = floor * p.voidage[i];
      p.density[i] = rho > least ? rho : least;
    });
  }

  void place_walls() {
    const SphParticleView p = view();
    const SphWallView w{vertex_.data(), vertex_velocity_.data(), triangle_.data(), binding_.data()};
    Exec::for_each(walls_, [=] TUMBLER_LAMBDA(int k) { sph_place_wall_particle(k, p, w); });
  }

  /// Sorts the particles' slots by cell and marks each cell's range.
  /// Every `reorder_interval` steps the fluid particles' slots are sorted by cell, so that
  /// neighbours sit near one another in memory (the neighbour passes read them through the
  /// cells); `id` keeps each slot's particle. A stable sort: the same order on every backend.
  static constexpr int reorder_interval = 10;
  void reorder_fluid() {
    const SphParticleView p = view();
    const SphGridView g = grid_;
    int* keys = keys_.data();
    int* order = sorted_.data();
    Exec::for_each(fluid_, [=] TUMBLER_LAMBDA(int i) {
      keys[i] = sph_cell_index(g, p.position[i]);
      order[i] = i;
    });
    Exec::sort_by_key(keys, order, fluid_, cell_count_);
    gather(position_, scratch_vec3_, order);
    gather(velocity_, scratch_vec3_, order);
    gather(acceleration_, scratch_vec3_, order);
    gather(density_, scratch_real_, order);
    gather(viscosity_, scratch_real_, order);
    gather(voidage_, scratch_real_, order);
    gather(coupling_acceleration_, scratch_vec3_, order);
    gather(id_, scratch_int_, order);
  }
  /// The fluid part of `b` permuted by `order` (new slot k takes old slot order[k]).
  template <class T>
  void gather(Buffer<T>& b, Buffer<T>& scratch, const int* order) {
    T* from = b.data();
    T* to = scratch.data();
    Exec::for_each(fluid_, [=] TUMBLER_LAMBDA(int k) { to[k] = from[order[k]]; });
    Exec::for_each(fluid_, [=] TUMBLER_LAMBDA(int k) { from[k] = to[k]; });
  }

  void bin() {
    if (steps_ % reorder_interval == 0)
      reorder_fluid();
    bin_cells();
  }
  /// Each particle's cell (fluid and walls apart) and each cell's range of the sorted slots.
  void bin_cells() {
    const SphParticleView p = view();
    const SphGridView g = grid_;
    int* keys = keys_.data();
    int* sorted = sorted_.data();
    const int fluid = fluid_;
    Exec::for_each(n_, [=] TUMBLER_LAMBDA(int i) {
      keys[i] = 2 * sph_cell_index(g, p.position[i]) + (i < fluid ? 0 : 1);
      sorted[i] = i;
    });
    Exec::sort_by_key(keys, sorted, n_, 2 * cell_count_);
    mark_cells(keys, n_, cell_start_.data(), cell_end_.data(), 2 * cell_count_);
  }

  /// Each cell's range of the sorted keys (empty cells: start = end = 0).
  static void mark_cells(const int* keys, int n, int* start, int* end, int cells) {
    Exec::for_each(cells, [=] TUMBLER_LAMBDA(int c) {
      start[c] = 0;
      end[c] = 0;
    });
    Exec::for_each(n, [=] TUMBLER_LAMBDA(int k) {
      const int c = keys[k];
      if (k == 0 || keys[k - 1] != c)
        start[c] = k;
      if (k == n - 1 || keys[k + 1] != c)
        end[c] = k + 1;
    });
  }

  /// Pressures, the wall particles' state, the viscosities, the fluid's accelerations and the
  /// fluid's force on each wall particle, at the present positions and densities (a member each,
  /// so that a profile names each kernel).
  void compute_acceleration() {
    update_pressures();
    update_wall_state();
    if (!params_.newtonian)
      update_viscosities();
    update_accelerations();
    update_wall_forces();
  }
  void update_pressures() {
    const SphParticleView p = view();
    const TaitEquationOfState eos = params_.eos;
    Exec::for_each(fluid_, [=] TUMBLER_LAMBDA(int i) {
      // The pulp carries no tension: a particle thinned below its rest density (a splash, fluid
      // leaving the bed) has zero pressure, instead of pulling its neighbours together.
      const real pressure = eos.pressure(p.density[i] / p.voidage[i]);
      p.pressure[i] = pressure > 0 ? pressure : real(0);
    });
  }
  void update_wall_state() {
    const SphParticleView p = view();
    const SphGridView g = grid_;
    const SphParameters s = params_;
    const int fluid = fluid_;
    Exec::for_each(walls_, [=] TUMBLER_LAMBDA(int w) { sph_wall_state(fluid + w, p, g, s); });
  }
  void update_viscosities() {
    const SphParticleView p = view();
    const SphGridView g = grid_;
    const SphParameters s = params_;
    Exec::for_each(fluid_, [=] TUMBLER_LAMBDA(int i) { sph_fluid_viscosity(i, p, g, s); });
  }
  void update_accelerations() {
    const SphParticleView p = view();
    const SphGridView g = grid_;
    const SphParameters s = params_;
    Exec::for_each(fluid_, [=] TUMBLER_LAMBDA(int i) {
      p.acceleration[i] = sph_fluid_acceleration(i, p, g, s);
    });
  }
  void update_wall_forces() {
    const SphParticleView p = view();
    const SphGridView g = grid_;
    const SphParameters s = params_;
    const int fluid = fluid_;
    Vec3* force = wall_force_.data();
    Exec::for_each(walls_,
                   [=] TUMBLER_LAMBDA(int w) { force[w] = sph_wall_force(fluid + w, p, g, s); });
  }

  void setup_grid() {
    SphGridView& g = grid_;
    const double reach = 2 * params_.kernel.h;
    const double lo[3] = {setup_.domain_min.x, setup_.domain_min.y, setup_.domain_min.z};
    const double hi[3] = {setup_.domain_max.x, setup_.domain_max.y, setup_.domain_max.z};
    long long total = 1;
    for (int a = 0; a < 3; ++a) {
      const double length = hi[a] - lo[a];
      g.periodic[a] = setup_.periodic[a] ? 1 : 0;
      g.cells[a] = std::max(1, int(std::floor(length / reach)));
      g.cell_size[a] = real(length / g.cells[a]);
      g.period[a] = real(length);
      total *= g.cells[a];
    }
    g.origin = setup_.domain_min;
    if (total > 200000000LL)
      throw std::invalid_argument("SphFluidSetup: the domain holds " + std::to_string(total) +
                                  " cells of 2h (allowed: at most 2e8); shrink domain_min/max");
    cell_count_ = int(total);
    g.kinds = 2;  // the fluid's run and the walls' in each cell (bin)
    g.split = fluid_;
    cell_start_.resize(2 * std::size_t(cell_count_));
    cell_end_.resize(2 * std::size_t(cell_count_));
    g.cell_start = cell_start_.data();
    g.cell_end = cell_end_.data();
    g.sorted = sorted_.data();
  }

 private:
  SphFluidSetup setup_;
  SphTimeStep step_;
  SphParameters params_;
  int fluid_ = 0, walls_ = 0, n_ = 0, cell_count_ = 0;
  double time_ = 0;
  long long steps_ = 0;
  SphGridView grid_{};
  Buffer<Vec3> position_, velocity_, viscous_velocity_, acceleration_, wall_force_, wall_impulse_;
  Buffer<real> density_, density_rate_, pressure_, viscosity_;
  Buffer<int> keys_, sorted_, cell_start_, cell_end_, triangle_, id_, scratch_int_;
  Buffer<Vec3> scratch_vec3_;
  Buffer<real> scratch_real_;
  Buffer<real> voidage_;
  Buffer<Vec3> coupling_acceleration_;
  // The balls of the charge (set_solid_phase), in the setup's order, and their own cell grid.
  int balls_ = 0, ball_cell_count_ = 0;
  int ball_fluid_reach_ = 1;  ///< the fluid grid's cells that the coarse kernel's support spans
  SphGridView ball_grid_{};
  SphCouplingParameters coupling_{};
  Buffer<Vec3> ball_position_, ball_velocity_, ball_force_;
  Buffer<real> ball_radius_, ball_weight_;
  Buffer<int> ball_keys_, ball_sorted_, ball_cell_start_, ball_cell_end_;
  Buffer<Vec3> vertex_, vertex_velocity_;
  Buffer<SphWallBinding> binding_;
  std::vector<SphWallBinding> binding_host_;
  // The charge as a porous medium (set_porous_field; radial 0: none).
  SphPorousField porous_field_;
  SphPorousView porous_{};
  Buffer<real> porous_fraction_;
  Buffer<Vec3> porous_velocity_;
};

}  // namespace tumbler::charge::detail
