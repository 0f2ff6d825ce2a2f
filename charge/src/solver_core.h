#pragma once
/// @file solver_core.h
/// The DEM time loop, written once over an execution policy `Exec` that provides buffers
/// and a handful of parallel primitives (for_each, scan, sort, reductions). The CPU
/// backend instantiates it with OpenMP primitives (cpu_execution.h), the CUDA backend with
/// kernel launches and thrust (cuda_execution.cuh). All physics is in particle_step.h.
///
/// Extended-lambda rules of nvcc shape this file: lambdas capture only local copies of
/// views (never `this`), and every member that defines one is public.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "tumbler/charge/charge_solver.h"
#include "tumbler/charge/particle_step.h"
#include "tumbler/execution/host_device.h"

namespace tumbler::charge::detail {

template <class Exec>
struct ParticleBuffers {
  template <class T>
  using Buffer = typename Exec::template Buffer<T>;
  Buffer<Vec3> position, velocity, spin, force, torque, position_at_build, shell_position_at_build;
  Buffer<real> radius, mass, inertia, wall_torque;
  Buffer<int> material, id;

  void resize(int n) {
    for (auto* b : {&position, &velocity, &spin, &force, &torque, &position_at_build,
                    &shell_position_at_build})
      b->resize(n);
    for (auto* b : {&radius, &mass, &inertia, &wall_torque})
      b->resize(n);
    material.resize(n);
    id.resize(n);
  }
  ParticleView view(int n) {
    return ParticleView{position.data(),
                        velocity.data(),
                        spin.data(),
                        force.data(),
                        torque.data(),
                        radius.data(),
                        mass.data(),
                        inertia.data(),
                        material.data(),
                        id.data(),
                        position_at_build.data(),
                        shell_position_at_build.data(),
                        wall_torque.data(),
                        n};
  }
};

/// The wall corners' impulses onto their vertices: vertex v sums corners items[start[v]] ..
/// items[start[v + 1] - 1] (grouped by vertex, each vertex's in entry order) into j[v] and zeroes
/// them. Here a thread per vertex, the sum in entry order; a backend may specialize it (the CUDA
/// backend takes a warp per vertex: corner_flush_by_warps.cuh).
template <class Exec>
struct CornerFlush {
  static void run(int vertices, const int* start, const int* items, Vec3* impulse, Vec3* j) {
    Exec::for_each(vertices, [=] TUMBLER_LAMBDA(int v) {
      Vec3 sum{0, 0, 0};
      for (int k = start[v]; k < start[v + 1]; ++k) {
        sum += impulse[items[k]];
        impulse[items[k]] = Vec3{0, 0, 0};
      }
      j[v] += sum;
    });
  }
};

template <class Exec>
struct ListBuffers {
  typename Exec::template Buffer<int> offset, partner, active;
  typename Exec::template Buffer<ContactHistory> history;
  NeighbourListView view() {
    return {offset.data(), partner.data(), active.data(), history.data()};
  }
  void swap(ListBuffers& o) {
    offset.swap(o.offset);
    partner.swap(o.partner);
    active.swap(o.active);
    history.swap(o.history);
  }
};

template <class Exec>
class SolverCore final : public ChargeSolver {
 public:
  template <class T>
  using Buffer = typename Exec::template Buffer<T>;

  explicit SolverCore(const ChargeSetup& setup) : setup_(setup) {
    validate(setup);
    n_ = static_cast<int>(setup.position.size());
    upload_particles(setup);
    upload_walls(setup);
    setup_grid(setup);
    setup_spectrum(setup);
    step_.model = setup.model;
    pair_.upload(setup.pair);
    step_.pair = pair_.data();
    step_.material_count = setup.material_count;
    step_.gravity = setup.gravity;
    step_.dt = real(setup.time_step);
    step_.skin = real(setup.skin);
    step_.contact_tolerance = real(setup.contact_tolerance);
    step_.external_force = nullptr;
    set_angle(0.0);
    step_.shell_omega = 0;
    flag_.upload(std::vector<int>{0});
    wall_bins_flag_.upload(std::vector<int>{0});
    overflow_.upload(std::vector<int>{0});
    rebuild_lists();
    compute_forces();
  }

  // ---------------------------------------------------------------- ChargeSolver
  void advance(int steps) override {
    for (int s = 0; s < steps; ++s) {
      const double next_angle = angle_ + omega_ * setup_.time_step;
      integrate(next_angle);
      time_ += setup_.time_step;
      set_angle(next_angle);
      ++stats_.steps;
      ++steps_since_torque_;
      if (lists_stale_ || Exec::read(flag_.data()) != 0)
        rebuild_lists();
      compute_forces();
    }
  }
  void set_shell_omega(double omega) override {
    omega_ = omega;
    step_.shell_omega = real(omega);
  }
  double shell_angle() const override { return angle_; }
  double shell_omega() const override { return omega_; }
  double time() const override { return time_; }
  double time_step() const override { return setup_.time_step; }
  Backend backend() const override { return Exec::on_device ? Backend::cuda : Backend::cpu; }
  ChargeStatistics statistics() const override { return stats_; }
  ContactCounts contact_counts() const override {
    return ContactCounts{active_entries(particle_list_, stats_.particle_list_entries),
                         active_entries(wall_list_, stats_.wall_list_entries)};
  }
  static std::int64_t active_entries(const ListBuffers<Exec>& list, std::int64_t entries) {
    const int* active = list.active.data();
    return std::int64_t(
        Exec::sum_of(int(entries), [=] TUMBLER_LAMBDA(int e) { return active[e] ? 1.0 : 0.0; }));
  }

  ParticleSnapshot snapshot() const override {
    std::vector<Vec3> x, v, w, f, t;
    std::vector<real> r, m, inertia;
    std::vector<int> mat, id;
    p_.position.download(x);
    p_.velocity.download(v);
    p_.spin.download(w);
    p_.force.download(f);
    p_.torque.download(t);
    p_.radius.download(r);
    p_.mass.download(m);
    p_.inertia.download(inertia);
    p_.material.download(mat);
    p_.id.download(id);
    ParticleSnapshot out;
    out.position.resize(n_);
    out.velocity.resize(n_);
    out.spin.resize(n_);
    out.force.resize(n_);
    out.radius.resize(n_);
    out.mass.resize(n_);
    out.material.resize(n_);
    out.velocity_now.resize(n_);
    out.spin_now.resize(n_);
    const real half = real(0.5 * setup_.time_step);
    for (int s = 0; s < n_; ++s) {
      const int k = id[s];
      out.position[k] = x[s];
      out.velocity[k] = v[s];
      out.spin[k] = w[s];
      out.force[k] = f[s];
      out.radius[k] = r[s];
      out.mass[k] = m[s];
      out.material[k] = mat[s];
      // v(t) = v(t - dt/2) + (dt/2) F(t)/m: forces are always those of the current positions.
      out.velocity_now[k] = v[s] + (half / m[s]) * f[s];
      out.spin_now[k] = w[s] + (half / inertia[s]) * t[s];
    }
    return out;
  }

  double take_mean_wall_torque(std::int64_t* steps_covered) override {
    real* torque = p_.wall_torque.data();
    const double sum = Exec::sum_of(n_, [=] TUMBLER_LAMBDA(int i) { return double(torque[i]); });
    Exec::for_each(n_, [=] TUMBLER_LAMBDA(int i) { torque[i] = 0; });
    const std::int64_t steps = steps_since_torque_;
    steps_since_torque_ = 0;
    if (steps_covered)
      *steps_covered = steps;
    return steps > 0 ? sum / double(steps) : 0.0;
  }

  std::vector<Vec3> take_vertex_impulse() override {
    std::vector<Vec3> out;
    if (!setup_.record_vertex_impulse)
      return std::vector<Vec3>(wall_vertex_count_, Vec3{0, 0, 0});
    flush_corner_impulses();
    vertex_impulse_.download(out);
    Vec3* j = vertex_impulse_.data();
    Exec::for_each(wall_vertex_count_, [=] TUMBLER_LAMBDA(int i) { j[i] = Vec3{0, 0, 0}; });
    return out;
  }

  WallWear take_wall_wear() override {
    WallWear out;
    if (!setup_.record_wall_wear)
      return out;
    std::vector<double> all;
    wear_.download(all);
    double* wear = wear_.data();
    Exec::for_each(int(all.size()), [=] TUMBLER_LAMBDA(int k) { wear[k] = 0; });
    const auto n = std::size_t(wall_triangle_count_);
    for (int q = 0; q < wall_wear_quantity_count; ++q)
      wear_field(out, WallWearQuantity(q)).assign(all.begin() + q * n, all.begin() + (q + 1) * n);
    return out;
  }

  /// The vector of `out` that holds quantity q.
  static std::vector<double>& wear_field(WallWear& out, WallWearQuantity q) {
    return out.*wall_wear_field(q).member;
  }

  void set_external_forces(const std::vector<Vec3>& by_id) override {
    if (by_id.empty()) {
      step_.external_force = nullptr;
      return;
    }
    if (static_cast<int>(by_id.size()) != n_)
      throw std::invalid_argument("set_external_forces: " + std::to_string(by_id.size()) +
                                  " forces for " + std::to_string(n_) + " particles");
    external_force_.upload(by_id);
    step_.external_force = external_force_.data();
  }
  void set_wall_vertices(const std::vector<Vec3>& position,
                         const std::vector<Vec3>& velocity) override {
    if (static_cast<int>(position.size()) != wall_vertex_count_ ||
        static_cast<int>(velocity.size()) != wall_vertex_count_)
      throw std::invalid_argument("set_wall_vertices: vertex count differs from the walls'");
    vertex_.upload(position);
    vertex_velocity_.upload(velocity);
    wall_vertices_written();
  }

  WallVertexArrays wall_vertex_arrays() override {
    return {vertex_.data(), vertex_velocity_.data(),
            setup_.record_vertex_impulse ? vertex_impulse_.data() : nullptr, wall_vertex_count_};
  }

  // The wall lists hold every triangle within reach of a particle plus the skin. They stay valid
  // while particles and walls have each moved less than half the skin since they were built; a
  // deforming liner moves a fraction of a millimetre per exchange, so most exchanges keep the
  // lists. The bins (built on the host, they only serve list builds) pad every triangle by
  // bin_margin_, so they too last until the wall has moved that far.
  void wall_vertices_written() override {
    // The verdicts stay in the backend's memory, nothing comes back: a vertex beyond half the
    // skin raises the slots' moved flag (the step reads it anyway), one beyond the bins' margin
    // the bins' flag (read at the next list build). (sqrt is monotonic and correctly rounded, so
    // a vertex-wise test is the test of the largest shift.)
    const Vec3* x = vertex_.data();
    const Vec3* at_bins = vertex_at_bins_.data();
    const Vec3* at_build = vertex_at_build_.data();
    const double bins_margin = bin_margin_, lists_margin = 0.5 * setup_.skin;
    int* lists_flag = flag_.data();
    int* bins_flag = wall_bins_flag_.data();
    Exec::for_each(wall_vertex_count_, [=] TUMBLER_LAMBDA(int i) {
      if (shift(x[i], at_bins[i]) > bins_margin)
        *bins_flag = 1;
      if (shift(x[i], at_build[i]) > lists_margin)
        *lists_flag = 1;
    });
  }
  /// Whether the bins are stale: flagged on the host, or by wall_vertices_written.
  bool wall_bins_stale() const {
    return wall_bins_stale_ || Exec::read(wall_bins_flag_.data()) != 0;
  }

  /// How far a wall vertex moved from `then` to `now` [m].
  static TUMBLER_HD_INLINE double shift(const Vec3& now, const Vec3& then) {
    const Vec3 d = now - then;
    return std::sqrt(double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z);
  }

  void flush_vertex_impulse() override {
    if (setup_.record_vertex_impulse)
      flush_corner_impulses();
  }

  /// The wall vertices now, copied into `to` in the backend's memory.
  void copy_wall_vertices_to(Buffer<Vec3>& to) {
    to.resize(std::size_t(wall_vertex_count_));
    const Vec3* from = vertex_.data();
    Vec3* into = to.data();
    Exec::for_each(wall_vertex_count_, [=] TUMBLER_LAMBDA(int i) { into[i] = from[i]; });
  }

  CollisionSpectrum spectrum() const override {
    CollisionSpectrum s;
    spectrum_energy_.download(s.energy);
    spectrum_count_.download(s.count);
    useful_energy_.download(s.useful_energy);
    useful_count_.download(s.useful_count);
    s.bins = spectrum_.bins;
    s.pair_types = setup_.material_count * (setup_.material_count + 1) / 2;
    s.log10_min_energy = spectrum_.log10_min_energy;
    s.bins_per_decade = spectrum_.bins_per_decade;
    s.useful_threshold = spectrum_.useful_threshold;
    return s;
  }

  ChargeState save_state() const override {
    ChargeState st;
    st.time = time_;
    st.shell_angle = angle_;
    st.shell_omega = omega_;
    st.steps = stats_.steps;
    st.list_builds = stats_.list_builds;
    st.particle_list_entries = stats_.particle_list_entries;
    st.wall_list_entries = stats_.wall_list_entries;
    st.steps_since_torque = steps_since_torque_;
    st.moved_half_skin = Exec::read(flag_.data());
    st.walls_moved_half_skin = lists_stale_;
    st.wall_bins_stale = wall_bins_stale();
    p_.position.download(st.position);
    p_.velocity.download(st.velocity);
    p_.spin.download(st.spin);
    p_.force.download(st.force);
    p_.torque.download(st.torque);
    p_.position_at_build.download(st.position_at_build);
    p_.shell_position_at_build.download(st.shell_position_at_build);
    p_.radius.download(st.radius);
    p_.mass.download(st.mass);
    p_.inertia.download(st.inertia);
    p_.wall_torque.download(st.wall_torque);
    p_.material.download(st.material);
    p_.id.download(st.id);
    save_list(particle_list_, st.particle_list);
    save_list(wall_list_, st.wall_list);
    vertex_.download(st.wall_vertex);
    vertex_velocity_.download(st.wall_vertex_velocity);
    vertex_at_build_.download(st.wall_vertex_at_build);
    vertex_at_bins_.download(st.wall_vertex_at_bins);
    if (setup_.record_vertex_impulse) {
      corner_impulse_.download(st.corner_impulse);
      vertex_impulse_.download(st.vertex_impulse);
    }
    if (setup_.record_wall_wear)
      wear_.download(st.wear);
    if (step_.external_force)
      external_force_.download(st.external_force);
    spectrum_energy_.download(st.spectrum_energy);
    spectrum_count_.download(st.spectrum_count);
    useful_energy_.download(st.useful_energy);
    useful_count_.download(st.useful_count);
    return st;
  }

  static void save_list(const ListBuffers<Exec>& list, NeighbourListState& out) {
    list.offset.download(out.offset);
    list.partner.download(out.partner);
    list.active.download(out.active);
    list.history.download(out.history);
  }

  void restore_state(const ChargeState& st) override {
    check_state_fits(st);
    time_ = st.time;
    set_angle(st.shell_angle);
    set_shell_omega(st.shell_omega);
    stats_.steps = st.steps;
    stats_.list_builds = st.list_builds;
    stats_.particle_list_entries = st.particle_list_entries;
    stats_.wall_list_entries = st.wall_list_entries;
    steps_since_torque_ = st.steps_since_torque;
    Exec::write(flag_.data(), st.moved_half_skin);
    lists_stale_ = st.walls_moved_half_skin;
    p_.position.upload(st.position);
    p_.velocity.upload(st.velocity);
    p_.spin.upload(st.spin);
    p_.force.upload(st.force);
    p_.torque.upload(st.torque);
    p_.position_at_build.upload(st.position_at_build);
    p_.shell_position_at_build.upload(st.shell_position_at_build);
    p_.radius.upload(st.radius);
    p_.mass.upload(st.mass);
    p_.inertia.upload(st.inertia);
    p_.wall_torque.upload(st.wall_torque);
    p_.material.upload(st.material);
    p_.id.upload(st.id);
    // The bins as they were built (from the walls then), then the walls as they are now.
    vertex_.upload(st.wall_vertex_at_bins);
    build_wall_bins();
    vertex_.upload(st.wall_vertex);
    vertex_velocity_.upload(st.wall_vertex_velocity);
    walls_.vertex = vertex_.data();
    walls_.vertex_velocity = vertex_velocity_.data();
    vertex_at_build_.upload(st.wall_vertex_at_build);
    wall_bins_stale_ = st.wall_bins_stale;
    Exec::write(wall_bins_flag_.data(), 0);
    restore_list(particle_list_, st.particle_list);
    restore_list(wall_list_, st.wall_list);
    // What the lists imply (the partners' index, the corners' vertices), then the sums so far.
    index_pair_partners(int(st.particle_list_entries));
    if (setup_.record_vertex_impulse) {
      map_corners_to_vertices(int(st.wall_list_entries));
      corner_impulse_.upload(st.corner_impulse);
      vertex_impulse_.upload(st.vertex_impulse);
      walls_.corner_impulse = corner_impulse_.data();
    }
    if (setup_.record_wall_wear) {
      wear_.upload(st.wear);
      walls_.wear = wear_.data();
    }
    set_external_forces(st.external_force);
    spectrum_energy_.upload(st.spectrum_energy);
    spectrum_count_.upload(st.spectrum_count);
    useful_energy_.upload(st.useful_energy);
    useful_count_.upload(st.useful_count);
    setup_spectrum_view();
  }

  static void restore_list(ListBuffers<Exec>& list, const NeighbourListState& in) {
    list.offset.upload(in.offset);
    list.partner.upload(in.partner);
    list.active.upload(in.active);
    list.history.upload(in.history);
  }

  /// Throws std::invalid_argument naming the first part of `st` that does not fit this solver.
  void check_state_fits(const ChargeState& st) const {
    auto need = [](bool ok, const std::string& what) {
      if (!ok)
        throw std::invalid_argument("charge state: " + what + " does not fit this solver's setup");
    };
    const std::size_t n = std::size_t(n_);
    for (const auto* v : {&st.position, &st.velocity, &st.spin, &st.force, &st.torque,
                          &st.position_at_build, &st.shell_position_at_build})
      need(v->size() == n, "a particle array's length (" + std::to_string(v->size()) + " for " +
                               std::to_string(n) + " particles)");
    for (const auto* v : {&st.radius, &st.mass, &st.inertia, &st.wall_torque})
      need(v->size() == n, "a particle array's length");
    need(st.material.size() == n && st.id.size() == n, "the materials or ids");
    const std::size_t nv = std::size_t(wall_vertex_count_);
    for (const auto* v : {&st.wall_vertex, &st.wall_vertex_velocity, &st.wall_vertex_at_build,
                          &st.wall_vertex_at_bins})
      need(v->size() == nv, "the wall vertex count");
    auto list_fits = [&](const NeighbourListState& l, std::int64_t entries, const char* name) {
      const std::size_t e = std::size_t(std::max<std::int64_t>(entries, 1));
      need(l.offset.size() == n + 1 && l.partner.size() >= e && l.active.size() >= e &&
               l.history.size() >= e && std::int64_t(l.offset.back()) == entries,
           std::string("the ") + name + " list");
    };
    list_fits(st.particle_list, st.particle_list_entries, "particle");
    list_fits(st.wall_list, st.wall_list_entries, "wall");
    need(st.corner_impulse.size() ==
                 (setup_.record_vertex_impulse
                      ? std::size_t(std::max<std::int64_t>(3 * st.wall_list_entries, 1))
                      : 0) &&
             st.vertex_impulse.size() == (setup_.record_vertex_impulse ? nv : 0),
         "the vertex impulses (recorded or not)");
    need(st.wear.size() == (setup_.record_wall_wear
                                ? std::size_t(wall_wear_quantity_count) * wall_triangle_count_
                                : 0),
         "the wear (recorded or not)");
    need(st.spectrum_energy.size() == spectrum_energy_.size() &&
             st.spectrum_count.size() == spectrum_count_.size() &&
             st.useful_energy.size() == useful_energy_.size() &&
             st.useful_count.size() == useful_count_.size(),
         "the collision spectra's bins");
    need(st.external_force.empty() || st.external_force.size() == n, "the external forces");
  }

  // ---------------------------------------------------------------- setup
  static void validate(const ChargeSetup& s) {
    const std::size_t n = s.position.size();
    if (s.velocity.size() != n || s.spin.size() != n || s.radius.size() != n ||
        s.density.size() != n || s.material.size() != n)
      throw std::invalid_argument("ChargeSetup: particle arrays differ in length");
    if (s.material_count <= 0 ||
        s.pair.size() != std::size_t(s.material_count) * std::size_t(s.material_count))
      throw std::invalid_argument("ChargeSetup: pair table does not match material_count");
    if (!(s.time_step > 0))
      throw std::invalid_argument("ChargeSetup: time_step must be > 0");
    if (!(s.skin > 0))
      throw std::invalid_argument("ChargeSetup: skin must be > 0");
    if (s.wall_triangle.size() % 3 != 0 ||
        s.wall_triangle.size() / 3 != s.wall_triangle_material.size())
      throw std::invalid_argument("ChargeSetup: wall triangles and materials differ");
    if (!s.wall_triangle_one_sided.empty() &&
        s.wall_triangle_one_sided.size() != s.wall_triangle_material.size())
      throw std::invalid_argument(
          "ChargeSetup: wall_triangle_one_sided must be empty or have one entry per triangle");
    for (int v : s.wall_triangle)
      if (v < 0 || std::size_t(v) >= s.wall_vertex.size())
        throw std::invalid_argument("ChargeSetup: wall triangle refers to a missing vertex");
    for (std::size_t i = 0; i < n; ++i) {
      if (!(s.radius[i] > 0) || !(s.density[i] > 0))
        throw std::invalid_argument("ChargeSetup: particle radius and density must be > 0");
      if (s.material[i] < 0 || s.material[i] >= s.material_count)
        throw std::invalid_argument("ChargeSetup: particle material out of range");
    }
    for (int m : s.wall_triangle_material)
      if (m < 0 || m >= s.material_count)
        throw std::invalid_argument("ChargeSetup: wall material out of range");
    if (s.periodic_z && s.domain_min.z != real(0))
      throw std::invalid_argument("ChargeSetup: a periodic z domain starts at z = 0");
    if (s.record_wall_wear && !(s.wear_impact_speed >= 0))
      throw std::invalid_argument("ChargeSetup: wear_impact_speed must be >= 0");
    if (s.record_wall_wear &&
        !(s.wear_peak_impact_angle_deg > 0 && s.wear_peak_impact_angle_deg <= 90))
      throw std::invalid_argument("ChargeSetup: wear_peak_impact_angle_deg must be in (0, 90]");
  }

  void upload_particles(const ChargeSetup& s) {
    std::vector<real> mass(n_), inertia(n_), zero(n_, real(0));
    std::vector<int> id(n_);
    max_radius_ = 0;
    for (int i = 0; i < n_; ++i) {
      const real r = s.radius[i];
      mass[i] = real(4.0 / 3.0 * M_PI) * r * r * r * s.density[i];
      inertia[i] = real(0.4) * mass[i] * r * r;
      id[i] = i;
      max_radius_ = std::max(max_radius_, double(r));
    }
    p_.resize(n_);
    scratch_.resize(n_);
    p_.position.upload(s.position);
    p_.velocity.upload(s.velocity);
    p_.spin.upload(s.spin);
    p_.radius.upload(s.radius);
    p_.mass.upload(mass);
    p_.inertia.upload(inertia);
    p_.material.upload(s.material);
    p_.id.upload(id);
    p_.wall_torque.upload(zero);
    keys_.resize(n_);
    slots_.resize(n_);
    counts_.resize(n_ + 1);
  }

  void upload_walls(const ChargeSetup& s) {
    wall_vertex_count_ = static_cast<int>(s.wall_vertex.size());
    wall_triangle_count_ = static_cast<int>(s.wall_triangle_material.size());
    host_triangle_ = s.wall_triangle;
    vertex_.upload(s.wall_vertex);
    vertex_at_build_.upload(s.wall_vertex);
    vertex_velocity_.upload(std::vector<Vec3>(s.wall_vertex.size(), Vec3{0, 0, 0}));
    triangle_.upload(s.wall_triangle);
    triangle_material_.upload(s.wall_triangle_material);
    triangle_one_sided_.upload(s.wall_triangle_one_sided);
    if (s.record_vertex_impulse)
      vertex_impulse_.upload(std::vector<Vec3>(s.wall_vertex.size(), Vec3{0, 0, 0}));
    if (s.record_wall_wear)
      wear_.upload(
          std::vector<double>(std::size_t(wall_wear_quantity_count) * wall_triangle_count_, 0.0));
    walls_.wear_impact_speed = real(s.wear_impact_speed);
    walls_.wear_peak_angle = real(s.wear_peak_impact_angle_deg * M_PI / 180.0);
    build_wall_bins();
  }

  /// Uniform bins over the triangles' bounding box (shell frame) as the walls are now; a triangle
  /// is listed in every bin its bounding box overlaps.
  void build_wall_bins() {
    const auto started = std::chrono::steady_clock::now();
    build_wall_bins_on_host();
    ++stats_.wall_bin_builds;
    stats_.wall_bin_build_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  }
  void build_wall_bins_on_host() {
    TriangleWallView& w = walls_;
    std::vector<Vec3> x;
    vertex_.download(x);
    copy_wall_vertices_to(vertex_at_bins_);
    w.triangle_count = wall_triangle_count_;
    w.vertex_count = wall_vertex_count_;
    if (wall_triangle_count_ == 0) {
      bin_offset_.upload(std::vector<int>{0, 0});
      w.bins_x = w.bins_y = w.bins_z = 1;
      w.bin_size = 1;
      w.bin_origin = Vec3{0, 0, 0};
    } else {
      Vec3 lo = x[0], hi = x[0];
      for (const Vec3& v : x) {
        lo = Vec3{std::min(lo.x, v.x), std::min(lo.y, v.y), std::min(lo.z, v.z)};
        hi = Vec3{std::max(hi.x, v.x), std::max(hi.y, v.y), std::max(hi.z, v.z)};
      }
      const double size = std::max(2.0 * max_radius_ + setup_.skin, 1e-6);
      bin_margin_ = 0.5 * setup_.skin;
      const real margin = real(bin_margin_);
      auto bins = [&](real a, real b) { return std::max(1, int(std::ceil((b - a) / size)) + 1); };
      w.bin_origin = lo;
      w.bin_size = real(size);
      w.bins_x = bins(lo.x, hi.x);
      w.bins_y = bins(lo.y, hi.y);
      w.bins_z = bins(lo.z, hi.z);
      const long long total = (long long)w.bins_x * w.bins_y * w.bins_z;
      if (total > 50'000'000)
        throw std::invalid_argument("walls: too many triangle bins");
      std::vector<std::vector<int>> members(total);
      for (int t = 0; t < wall_triangle_count_; ++t) {
        Vec3 a = x[host_triangle_[3 * t]], b = a;
        for (int k = 1; k < 3; ++k) {
          const Vec3 v = x[host_triangle_[3 * t + k]];
          a = Vec3{std::min(a.x, v.x), std::min(a.y, v.y), std::min(a.z, v.z)};
          b = Vec3{std::max(b.x, v.x), std::max(b.y, v.y), std::max(b.z, v.z)};
        }
        a = a - Vec3{margin, margin, margin};
        b = b + Vec3{margin, margin, margin};
        auto cell = [&](real v, real o, int nb) {
          return clamp_int(int(std::floor((v - o) / size)), 0, nb - 1);
        };
        for (int z = cell(a.z, lo.z, w.bins_z); z <= cell(b.z, lo.z, w.bins_z); ++z)
          for (int y = cell(a.y, lo.y, w.bins_y); y <= cell(b.y, lo.y, w.bins_y); ++y)
            for (int x = cell(a.x, lo.x, w.bins_x); x <= cell(b.x, lo.x, w.bins_x); ++x)
              members[(std::size_t(z) * w.bins_y + y) * w.bins_x + x].push_back(t);
      }
      std::vector<int> offset(total + 1, 0), list;
      for (long long b = 0; b < total; ++b) {
        offset[b + 1] = offset[b] + int(members[b].size());
        list.insert(list.end(), members[b].begin(), members[b].end());
      }
      bin_offset_.upload(offset);
      bin_triangle_.upload(list);
    }
    w.vertex = vertex_.data();
    w.vertex_velocity = vertex_velocity_.data();
    w.triangle = triangle_.data();
    w.triangle_material = triangle_material_.data();
    w.triangle_one_sided =
        setup_.wall_triangle_one_sided.empty() ? nullptr : triangle_one_sided_.data();
    w.corner_impulse = setup_.record_vertex_impulse ? corner_impulse_.data() : nullptr;
    w.wear = setup_.record_wall_wear ? wear_.data() : nullptr;
    w.bin_offset = bin_offset_.data();
    w.bin_triangle = bin_triangle_.data();
  }

  void setup_grid(const ChargeSetup& s) {
    CellGridView& g = grid_;
    const double size = 2.0 * max_radius_ + s.skin;
    g.cell_size = real(size);
    g.origin = s.domain_min;
    auto cells = [&](real a, real b) { return std::max(1, int(std::floor((b - a) / size))); };
    g.cells_x = cells(s.domain_min.x, s.domain_max.x);
    g.cells_y = cells(s.domain_min.y, s.domain_max.y);
    g.cells_z = cells(s.domain_min.z, s.domain_max.z);
    g.periodic_z = s.periodic_z ? 1 : 0;
    g.period_z = s.domain_max.z;
    // The shortest periodic image is the only one within reach while the reach is under half
    // the period; the cell search then takes any number of cells along z (a grid of two visits
    // each once: distinct_z_neighbour).
    if (s.periodic_z && !(2 * size < double(s.domain_max.z)))
      throw std::invalid_argument("periodic length " + std::to_string(double(s.domain_max.z)) +
                                  " m is not longer than twice the largest diameter plus skin (" +
                                  std::to_string(2 * size) +
                                  " m): a pair would be within reach of two of its images");
    const long long total = (long long)g.cells_x * g.cells_y * g.cells_z;
    if (total > 200'000'000)
      throw std::invalid_argument("particle grid: too many cells");
    cell_count_ = int(total);
    cell_start_.resize(cell_count_);
    cell_end_.resize(cell_count_);
    g.cell_start = cell_start_.data();
    g.cell_end = cell_end_.data();
  }

  void setup_spectrum(const ChargeSetup& s) {
    const int types = s.material_count * (s.material_count + 1) / 2;
    spectrum_energy_.upload(std::vector<double>(std::size_t(types) * 2 * s.spectrum_bins, 0.0));
    spectrum_count_.upload(
        std::vector<unsigned long long>(std::size_t(types) * 2 * s.spectrum_bins, 0));
    useful_energy_.upload(std::vector<double>(types, 0.0));
    useful_count_.upload(std::vector<unsigned long long>(types, 0));
    setup_spectrum_view();
  }

  /// The spectra's view of their buffers.
  void setup_spectrum_view() {
    const ChargeSetup& s = setup_;
    spectrum_ = CollisionSpectrumView{spectrum_energy_.data(),
                                      spectrum_count_.data(),
                                      useful_energy_.data(),
                                      useful_count_.data(),
                                      std::log10(s.spectrum_min_energy),
                                      s.spectrum_bins_per_decade,
                                      s.spectrum_bins,
                                      s.material_count,
                                      s.useful_impact_energy};
  }

  void set_angle(double a) {
    angle_ = a;
    step_.shell_cos = real(std::cos(a));
    step_.shell_sin = real(std::sin(a));
  }

  // ---------------------------------------------------------------- the step
  void compute_forces() {
    const ParticleView p = p_.view(n_);
    const CellGridView g = grid_;
    const TriangleWallView w = walls_;
    const StepParameters s = step_;
    const NeighbourListView pl = particle_list_.view(), wl = wall_list_.view();
    const PairReactionView r = reaction_view();
    const CollisionSpectrumView sp = spectrum_;
    // The walls in the first pass on the CPU, in the second on the GPU (particle_step.h).
    Exec::for_each(n_, [=] TUMBLER_LAMBDA(int i) {
      compute_own_forces(i, p, g, w, s, pl, r, wl, sp, !Exec::on_device);
    });
    Exec::for_each(n_, [=] TUMBLER_LAMBDA(int i) {
      complete_particle_forces(i, p, w, s, pl, r, wl, sp, Exec::on_device);
    });
  }

  PairReactionView reaction_view() {
    return PairReactionView{pair_force_.data(), pair_torque_.data(), incoming_start_.data(),
                            incoming_.data()};
  }

  /// Groups items 0 .. count-1 by their keys (in [0, key_range)), each key's in item order (a
  /// stable sort): on return items[start[k]] .. items[start[k + 1] - 1] are key k's.
  void group_by_key(int* keys, int* items, int count, int key_range, int* start) {
    Exec::sort_by_key(keys, items, count, key_range);
    Exec::for_each(key_range + 1, [=] TUMBLER_LAMBDA(int k) {
      int lo = 0, hi = count;  // the first sorted item with a key >= k
      while (lo < hi) {
        const int mid = (lo + hi) / 2;
        if (keys[mid] < k)
          lo = mid + 1;
        else
          hi = mid;
      }
      start[k] = lo;
    });
  }

  /// After a particle-list build: every entry listed under its partner (the pair's higher
  /// slot), in entry order, for gather_pair_reactions.
  void index_pair_partners(int entries) {
    const int size = std::max(entries, 1);
    pair_force_.resize(size);
    pair_torque_.resize(size);
    incoming_.resize(size);
    incoming_key_.resize(size);
    incoming_start_.resize(n_ + 1);
    int* keys = incoming_key_.data();
    int* items = incoming_.data();
    const int* partner = particle_list_.partner.data();
    Exec::for_each(entries, [=] TUMBLER_LAMBDA(int e) {
      keys[e] = partner[e];
      items[e] = e;
    });
    group_by_key(keys, items, entries, n_, incoming_start_.data());
  }

  /// Leapfrog update of every slot, fused with the test of whether any slot moved more than
  /// half the skin since the lists were built (in either frame, the shell at `next_angle`):
  /// one pass over the particles, and the flag is only ever raised here and cleared by
  /// rebuild_lists(), so a step costs a single read of it.
  void integrate(double next_angle) {
    const ParticleView p = p_.view(n_);
    const StepParameters s = step_;
    StepParameters next = step_;
    next.shell_cos = real(std::cos(next_angle));
    next.shell_sin = real(std::sin(next_angle));
    const int periodic = grid_.periodic_z;
    const real period = grid_.period_z;
    const real half_skin = real(0.5) * step_.skin;
    int* moved = flag_.data();
    Exec::for_each(n_, [=] TUMBLER_LAMBDA(int i) {
      integrate_particle(i, p, s, periodic, period);
      if (displacement_since_build(i, p, next, periodic, period) > half_skin)
        *moved = 1;
    });
  }

  /// Sorts the slots by cell, rebuilds the cell grid and both Verlet lists, and carries
  /// every contact's history over to the new lists.
  void rebuild_lists() {
    const bool first = stats_.list_builds == 0;
    // The corner impulses belong to the entries of the lists about to be replaced.
    if (setup_.record_vertex_impulse && !first)
      flush_corner_impulses();
    if (wall_bins_stale()) {
      build_wall_bins();
      wall_bins_stale_ = false;
      Exec::write(wall_bins_flag_.data(), 0);
    }
    copy_wall_vertices_to(vertex_at_build_);
    int* keys = keys_.data();
    int* slots = slots_.data();
    {
      const ParticleView p = p_.view(n_);
      const CellGridView g = grid_;
      Exec::for_each(n_, [=] TUMBLER_LAMBDA(int i) {
        keys[i] = cell_index(g, p.position[i]);
        slots[i] = i;
      });
    }
    Exec::sort_by_key(keys, slots, n_, cell_count_);
    reorder(slots);
    {
      int* start = cell_start_.data();
      int* end = cell_end_.data();
      const int n = n_;
      Exec::for_each(cell_count_, [=] TUMBLER_LAMBDA(int c) {
        start[c] = -1;
        end[c] = -1;
      });
      Exec::for_each(n_, [=] TUMBLER_LAMBDA(int k) {
        if (k == 0 || keys[k] != keys[k - 1])
          start[keys[k]] = k;
        if (k == n - 1 || keys[k] != keys[k + 1])
          end[keys[k]] = k + 1;
      });
    }
    const int* old_slot = first ? nullptr : slots;
    old_particle_list_.swap(particle_list_);
    old_wall_list_.swap(wall_list_);
    stats_.particle_list_entries = build_list(particle_list_, old_particle_list_, old_slot, false);
    index_pair_partners(int(stats_.particle_list_entries));
    stats_.wall_list_entries = build_list(wall_list_, old_wall_list_, old_slot, true);
    if (setup_.record_vertex_impulse)
      map_corners_to_vertices(int(stats_.wall_list_entries));
    {
      const ParticleView p = p_.view(n_);
      const StepParameters s = step_;
      Exec::for_each(n_, [=] TUMBLER_LAMBDA(int i) {
        p.position_at_build[i] = p.position[i];
        p.shell_position_at_build[i] = to_shell_frame(s, p.position[i]);
      });
    }
    Exec::write(flag_.data(), 0);
    lists_stale_ = false;
    ++stats_.list_builds;
  }

  /// After a wall-list build: the corners (3 per entry) grouped by wall vertex, each vertex's in
  /// entry order (a stable sort), so that a flush sums them in an order no thread count changes;
  /// and the corner impulses zeroed.
  void map_corners_to_vertices(int entries) {
    const int corners = 3 * entries;
    corner_impulse_.resize(std::max(corners, 1));
    corner_vertex_.resize(std::max(corners, 1));
    vertex_corner_.resize(std::max(corners, 1));
    vertex_corner_start_.resize(wall_vertex_count_ + 1);
    walls_.corner_impulse = corner_impulse_.data();
    Vec3* impulse = corner_impulse_.data();
    int* keys = corner_vertex_.data();
    int* items = vertex_corner_.data();
    int* start = vertex_corner_start_.data();
    const int* partner = wall_list_.partner.data();
    const int* triangle = triangle_.data();
    Exec::for_each(corners, [=] TUMBLER_LAMBDA(int k) {
      keys[k] = triangle[3 * partner[k / 3] + k % 3];
      items[k] = k;
      impulse[k] = Vec3{0, 0, 0};
    });
    group_by_key(keys, items, corners, wall_vertex_count_, start);
  }

  /// Adds the corner impulses onto their vertices, each vertex's in entry order, and zeroes them
  /// (every corner belongs to one vertex, so each vertex clears its own).
  void flush_corner_impulses() {
    CornerFlush<Exec>::run(wall_vertex_count_, vertex_corner_start_.data(), vertex_corner_.data(),
                           corner_impulse_.data(), vertex_impulse_.data());
  }

  /// One list in compressed rows: each slot's entries found (Exec::build_rows: once on the CPU,
  /// count then write on the GPU), then every entry's partner and the history it carries over.
  std::int64_t build_list(ListBuffers<Exec>& list,
                          ListBuffers<Exec>& old,
                          const int* old_slot,
                          bool walls) {
    list.offset.resize(n_ + 1);
    const ParticleView p = p_.view(n_);
    const CellGridView g = grid_;
    const TriangleWallView w = walls_;
    const StepParameters s = step_;
    const NeighbourListView none{nullptr, nullptr, nullptr, nullptr};
    const NeighbourListView previous = old_slot ? old.view() : none;
    int* overflow = overflow_.data();
    Exec::write(overflow, 0);
    const int total = Exec::build_rows(
        n_,
        [=] TUMBLER_LAMBDA(int i, execution::RowSink<FoundEntry>& out) {
          if (walls) {
            if (!find_wall_neighbours(i, p, w, s, previous, old_slot, out))
              *overflow = 1;
          } else {
            find_particle_neighbours(i, p, g, s, previous, old_slot, out);
          }
        },
        counts_.data(), list.offset.data(), found_);
    if (Exec::read(overflow))
      throw std::runtime_error(
          "a particle is near more than " + std::to_string(max_wall_entries) +
          " wall triangles: refine the particle size or coarsen the wall mesh");
    list.partner.resize(std::max(total, 1));
    list.active.resize(std::max(total, 1));
    list.history.resize(std::max(total, 1));
    const FoundEntry* found = found_.data();
    int* partner = list.partner.data();
    int* active = list.active.data();
    ContactHistory* history = list.history.data();
    const int* old_active = previous.active;
    const ContactHistory* old_history = previous.history;
    Exec::for_each(total, [=] TUMBLER_LAMBDA(int e) {
      const FoundEntry f = found[e];
      partner[e] = f.partner;
      // Only a contact's history is carried over; an entry out of contact holds none.
      const int carried = f.old_entry >= 0 ? old_active[f.old_entry] : 0;
      active[e] = carried;
      if (carried)
        history[e] = old_history[f.old_entry];
    });
    return total;
  }

  /// Moves every per-slot field to the order `slots` (new slot k takes old slot slots[k]).
  void reorder(const int* slots) {
    const ParticleView a = p_.view(n_);
    const ParticleView b = scratch_.view(n_);
    Exec::for_each(n_, [=] TUMBLER_LAMBDA(int k) {
      const int o = slots[k];
      b.position[k] = a.position[o];
      b.velocity[k] = a.velocity[o];
      b.spin[k] = a.spin[o];
      b.force[k] = a.force[o];
      b.torque[k] = a.torque[o];
      b.radius[k] = a.radius[o];
      b.mass[k] = a.mass[o];
      b.inertia[k] = a.inertia[o];
      b.material[k] = a.material[o];
      b.id[k] = a.id[o];
      b.wall_torque[k] = a.wall_torque[o];
    });
    std::swap(p_, scratch_);
  }

  // ---------------------------------------------------------------- state
  ChargeSetup setup_;
  int n_ = 0;
  double max_radius_ = 0;
  ParticleBuffers<Exec> p_, scratch_;
  ListBuffers<Exec> particle_list_, old_particle_list_, wall_list_, old_wall_list_;
  Buffer<int> keys_, slots_, counts_, cell_start_, cell_end_;
  Buffer<Vec3> external_force_;  ///< by persistent id
  Buffer<FoundEntry> found_;     ///< the entries of the list being built, before their histories
  /// Per particle-list entry, what the pair gives its partner, and the entries grouped by
  /// partner (PairReactionView).
  Buffer<Vec3> pair_force_, pair_torque_;
  Buffer<int> incoming_, incoming_key_, incoming_start_;
  Buffer<int> flag_;  ///< raised when a slot or a wall vertex moved half the skin since the lists
  Buffer<int> wall_bins_flag_;  ///< raised when a wall vertex moved beyond bin_margin_
  Buffer<int> overflow_;        ///< raised when a wall list would overflow
  int cell_count_ = 0;
  CellGridView grid_{};
  // walls
  int wall_vertex_count_ = 0, wall_triangle_count_ = 0;
  Buffer<Vec3> vertex_at_build_;  ///< wall vertices when the lists were last built
  Buffer<Vec3> vertex_at_bins_;   ///< wall vertices when the bins were last built
  double bin_margin_ = 0;         ///< padding of every triangle in the bins [m]
  bool wall_bins_stale_ = false;  ///< the walls moved more than bin_margin_ since the bins
  std::vector<int> host_triangle_;
  Buffer<Vec3> vertex_, vertex_velocity_, vertex_impulse_;
  /// The wall-list entries' corner impulses (TriangleWallView::corner_impulse), each corner's
  /// vertex, and the corners sorted by vertex: vertex v's are vertex_corner_[k] for k in
  /// [vertex_corner_start_[v], vertex_corner_start_[v + 1]).
  Buffer<Vec3> corner_impulse_;
  Buffer<int> corner_vertex_, vertex_corner_, vertex_corner_start_;
  Buffer<double> wear_;  ///< [WallWearQuantity][triangle], when recorded
  Buffer<int> triangle_, triangle_material_, triangle_one_sided_, bin_offset_, bin_triangle_;
  TriangleWallView walls_{};
  // spectra
  Buffer<double> spectrum_energy_, useful_energy_;
  Buffer<unsigned long long> spectrum_count_, useful_count_;
  CollisionSpectrumView spectrum_{};
  Buffer<ContactPairParameters> pair_;
  StepParameters step_{};
  double angle_ = 0, omega_ = 0, time_ = 0;
  std::int64_t steps_since_torque_ = 0;
  bool lists_stale_ = false;
  ChargeStatistics stats_;
};

}  // namespace tumbler::charge::detail
