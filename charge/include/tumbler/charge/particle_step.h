#pragma once
/// @file particle_step.h
/// The per-particle work of a DEM step: building the Verlet lists, the contact forces,
/// the collision bookkeeping and the leapfrog update. Each function does the work of one
/// particle slot i; the CPU backend calls it in an OpenMP loop, the CUDA backend from one
/// thread per particle. No backend restates any of it.

#include <cmath>

#include "tumbler/charge/contact_force.h"
#include "tumbler/charge/step_view.h"
#include "tumbler/charge/triangle_contact.h"
#include "tumbler/execution/row_sink.h"

namespace tumbler::charge {

/// Most triangles one particle's wall list may hold; more is reported as an overflow.
inline constexpr int max_wall_entries = 64;
/// Most simultaneous triangle contacts of one particle before the smooth-wall rule.
inline constexpr int max_wall_contacts = 16;

// ---------------------------------------------------------------------------
// Small helpers
// ---------------------------------------------------------------------------

TUMBLER_HD_INLINE void atomic_add(double* target, double value) {
#if defined(__CUDA_ARCH__)
  atomicAdd(target, value);
#else
#pragma omp atomic
  *target += value;
#endif
}

TUMBLER_HD_INLINE void atomic_add(unsigned long long* target, unsigned long long value) {
#if defined(__CUDA_ARCH__)
  atomicAdd(target, value);
#else
#pragma omp atomic
  *target += value;
#endif
}

TUMBLER_HD_INLINE void atomic_add(float* target, float value) {
#if defined(__CUDA_ARCH__)
  atomicAdd(target, value);
#else
#pragma omp atomic
  *target += value;
#endif
}

TUMBLER_HD_INLINE int clamp_int(int v, int lo, int hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}

/// Cell coordinates of a point in the particle grid (clamped to the grid; z wrapped if periodic).
TUMBLER_HD_INLINE void cell_coordinates(const CellGridView& g, Vec3 p, int& cx, int& cy, int& cz) {
  cx = clamp_int(static_cast<int>(std::floor((p.x - g.origin.x) / g.cell_size)), 0, g.cells_x - 1);
  cy = clamp_int(static_cast<int>(std::floor((p.y - g.origin.y) / g.cell_size)), 0, g.cells_y - 1);
  if (g.periodic_z) {
    cz = clamp_int(static_cast<int>(std::floor(p.z * g.cells_z / g.period_z)), 0, g.cells_z - 1);
  } else {
    cz =
        clamp_int(static_cast<int>(std::floor((p.z - g.origin.z) / g.cell_size)), 0, g.cells_z - 1);
  }
}

TUMBLER_HD_INLINE int cell_index(const CellGridView& g, Vec3 p) {
  int cx, cy, cz;
  cell_coordinates(g, p, cx, cy, cz);
  return (cz * g.cells_y + cy) * g.cells_x + cx;
}

/// Position of a particle in the frame turning with the shell.
TUMBLER_HD_INLINE Vec3 to_shell_frame(const StepParameters& s, Vec3 p) {
  return rotate_z(p, s.shell_cos, -s.shell_sin);
}

/// Adds one finished collision to the spectra (normal and shear energy binned separately;
/// a zero energy is not binned).
TUMBLER_HD_INLINE void record_collision(const CollisionSpectrumView& sp,
                                        int pair_type,
                                        real normal_energy,
                                        real shear_energy) {
  if (sp.energy == nullptr)
    return;
  const real e[2] = {normal_energy, shear_energy};
  for (int kind = 0; kind < 2; ++kind) {
    if (!(e[kind] > real(0)))
      continue;
    int bin = static_cast<int>(
        std::floor((std::log10(double(e[kind])) - sp.log10_min_energy) * sp.bins_per_decade));
    bin = clamp_int(bin, 0, sp.bins - 1);
    const int at = (pair_type * 2 + kind) * sp.bins + bin;
    atomic_add(&sp.energy[at], double(e[kind]));
    atomic_add(&sp.count[at], 1ull);
  }
  if (normal_energy >= sp.useful_threshold) {
    atomic_add(&sp.useful_energy[pair_type], double(normal_energy));
    atomic_add(&sp.useful_count[pair_type], 1ull);
  }
}

// ---------------------------------------------------------------------------
// Wall wear (definitions of the quantities: WallWear in charge_solver.h)
// ---------------------------------------------------------------------------

/// What a wall contact's history held before this step's contact_force(): the step's
/// dissipations are the differences, and a contact not active then means a collision begins.
struct WallContactStart {
  real normal_dissipation;
  real shear_dissipation;
  int began;
};

TUMBLER_HD_INLINE WallContactStart wall_contact_start(const ContactHistory& h, int was_active) {
  return WallContactStart{h.normal_dissipation, h.shear_dissipation, was_active ? 0 : 1};
}

/// Ductile-erosion weight of the impact angle alpha to the surface:
/// (alpha/alpha0) exp(1 - alpha/alpha0), 1 at alpha0 and 0 at grazing incidence.
TUMBLER_HD_INLINE real impact_angle_weight(real alpha, real alpha0) {
  const real x = alpha / alpha0;
  return x * std::exp(real(1) - x);
}

TUMBLER_HD_INLINE void add_wear(const TriangleWallView& w, WallWearQuantity q, int t, real value) {
  // Zero increments (a frictionless wall's shear terms, an elastic contact's dissipation)
  // skip the atomic: triangles under a bed are shared by many particles.
  if (value != real(0))
    atomic_add(&w.wear[std::size_t(q) * w.triangle_count + t], double(value));
}

/// Credits triangle t with a collision that begins with relative velocity v_rel and
/// approach speed vn.
TUMBLER_HD_INLINE void record_wall_impact(
    const TriangleWallView& w, int t, Vec3 v_rel, real vn, real mass) {
  const real approach = vn > real(0) ? vn : real(0);
  const real v0 = w.wear_impact_speed;
  const real excess = approach * approach - v0 * v0;
  add_wear(w, WallWearQuantity::impact_excess_energy, t,
           excess > real(0) ? real(0.5) * mass * excess : real(0));
  const real speed2 = norm2(v_rel);
  const real speed = std::sqrt(speed2);
  const real sin_alpha = speed > real(0) ? approach / speed : real(0);
  const real alpha = std::asin(sin_alpha < real(1) ? sin_alpha : real(1));
  add_wear(w, WallWearQuantity::impact_angle_energy, t,
           real(0.5) * mass * speed2 * impact_angle_weight(alpha, w.wear_peak_angle));
  add_wear(w, WallWearQuantity::impact_count, t, real(1));
}

/// Credits triangle t with one step of an accepted contact: k and f are its kinematics and
/// force, h its history after contact_force(), start what h held before.
TUMBLER_HD_INLINE void record_wall_wear(const TriangleWallView& w,
                                        int t,
                                        const ContactKinematics& k,
                                        const ContactForce& f,
                                        const ContactHistory& h,
                                        const WallContactStart& start,
                                        real mass,
                                        real dt) {
  const Vec3 fn = f.force - f.tangential;
  const real vn = dot(k.relative_velocity, k.normal);
  const real vt = norm(k.relative_velocity - vn * k.normal);
  const real fn_mag = norm(fn);
  add_wear(w, WallWearQuantity::normal_impulse, t, fn_mag * dt);
  add_wear(w, WallWearQuantity::shear_impulse, t, norm(f.tangential) * dt);
  add_wear(w, WallWearQuantity::normal_work, t, std::abs(dot(fn, k.relative_velocity)) * dt);
  add_wear(w, WallWearQuantity::shear_work, t,
           std::abs(dot(f.tangential, k.relative_velocity)) * dt);
  add_wear(w, WallWearQuantity::normal_dissipation, t,
           h.normal_dissipation - start.normal_dissipation);
  add_wear(w, WallWearQuantity::shear_dissipation, t,
           h.shear_dissipation - start.shear_dissipation);
  add_wear(w, WallWearQuantity::sliding_load, t, fn_mag * vt * dt);
  if (k.overlap > k.effective_radius)
    add_wear(w, WallWearQuantity::behind_face_steps, t, real(1));
  if (start.began)
    record_wall_impact(w, t, k.relative_velocity, vn, mass);
}

// ---------------------------------------------------------------------------
// Verlet lists
// ---------------------------------------------------------------------------

/// One entry of a list as it is found: the partner (slot or triangle) and the entry of the
/// previous lists that held the same pair (-1: none), whose history the new entry carries over.
struct FoundEntry {
  int partner;
  int old_entry;
};

/// The entry of the pair (old_i, old_partner) in the previous lists, or -1 if it had none.
TUMBLER_HD_INLINE int find_old_entry(const NeighbourListView& old, int old_i, int old_partner) {
  if (old.offset == nullptr)
    return -1;
  for (int e = old.offset[old_i]; e < old.offset[old_i + 1]; ++e)
    if (old.partner[e] == old_partner)
      return e;
  return -1;
}

/// Whether the z neighbour dz of a cell is a cell not yet visited: a periodic grid of one or two
/// cells along z wraps the neighbours onto the same cells.
TUMBLER_HD_INLINE bool distinct_z_neighbour(const CellGridView& g, int dz) {
  if (!g.periodic_z || dz == 0 || g.cells_z >= 3)
    return true;
  return g.cells_z == 2 && dz == -1;
}

/// The particle-list entries of slot i: every j > i whose surface is within `skin` of i's (each
/// pair once, in the row of its lower slot), pushed in cell order with the entry of the previous
/// list (built when old_slot mapped a new slot to the slot it had then; old_slot null: none) that
/// held the pair, in the row of the pair's lower slot then.
TUMBLER_HD_INLINE void find_particle_neighbours(int i,
                                                const ParticleView& p,
                                                const CellGridView& g,
                                                const StepParameters& s,
                                                const NeighbourListView& old,
                                                const int* old_slot,
                                                execution::RowSink<FoundEntry>& out) {
  const Vec3 xi = p.position[i];
  const real ri = p.radius[i];
  int cx, cy, cz;
  cell_coordinates(g, xi, cx, cy, cz);
  for (int dz = -1; dz <= 1; ++dz) {
    if (!distinct_z_neighbour(g, dz))
      continue;
    int z = cz + dz;
    if (g.periodic_z) {
      z = (z + g.cells_z) % g.cells_z;
    } else if (z < 0 || z >= g.cells_z) {
      continue;
    }
    for (int dy = -1; dy <= 1; ++dy) {
      const int y = cy + dy;
      if (y < 0 || y >= g.cells_y)
        continue;
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = cx + dx;
        if (x < 0 || x >= g.cells_x)
          continue;
        const int c = (z * g.cells_y + y) * g.cells_x + x;
        const int start = g.cell_start[c];
        if (start < 0)
          continue;
        // Slots are sorted by cell: a cell whose slots all lie at or below i holds no partner.
        if (g.cell_end[c] <= i + 1)
          continue;
        for (int j = start > i + 1 ? start : i + 1; j < g.cell_end[c]; ++j) {
          Vec3 r = p.position[j] - xi;
          r.z = periodic_delta(r.z, g.periodic_z, g.period_z);
          const real reach = ri + p.radius[j] + s.skin;
          if (norm2(r) >= reach * reach)
            continue;
          int old_entry = -1;
          if (old_slot) {
            const int a = old_slot[i], b = old_slot[j];
            old_entry = a < b ? find_old_entry(old, a, b) : find_old_entry(old, b, a);
          }
          out.push(FoundEntry{j, old_entry});
        }
      }
    }
  }
}

/// The wall-list entries of slot i: triangles within `skin` of its surface. Returns false when
/// more than max_wall_entries triangles are near (the caller reports it).
TUMBLER_HD_INLINE bool find_wall_neighbours(int i,
                                            const ParticleView& p,
                                            const TriangleWallView& w,
                                            const StepParameters& s,
                                            const NeighbourListView& old,
                                            const int* old_slot,
                                            execution::RowSink<FoundEntry>& out) {
  if (w.triangle_count == 0)
    return true;
  const Vec3 q = to_shell_frame(s, p.position[i]);
  const real reach = p.radius[i] + s.skin;
  const int x0 =
      clamp_int(int(std::floor((q.x - reach - w.bin_origin.x) / w.bin_size)), 0, w.bins_x - 1);
  const int x1 =
      clamp_int(int(std::floor((q.x + reach - w.bin_origin.x) / w.bin_size)), 0, w.bins_x - 1);
  const int y0 =
      clamp_int(int(std::floor((q.y - reach - w.bin_origin.y) / w.bin_size)), 0, w.bins_y - 1);
  const int y1 =
      clamp_int(int(std::floor((q.y + reach - w.bin_origin.y) / w.bin_size)), 0, w.bins_y - 1);
  const int z0 =
      clamp_int(int(std::floor((q.z - reach - w.bin_origin.z) / w.bin_size)), 0, w.bins_z - 1);
  const int z1 =
      clamp_int(int(std::floor((q.z + reach - w.bin_origin.z) / w.bin_size)), 0, w.bins_z - 1);
  int found[max_wall_entries];
  int n = 0;
  for (int z = z0; z <= z1; ++z)
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const int b = (z * w.bins_y + y) * w.bins_x + x;
        for (int k = w.bin_offset[b]; k < w.bin_offset[b + 1]; ++k) {
          const int t = w.bin_triangle[k];
          bool seen = false;
          for (int m = 0; m < n && !seen; ++m)
            seen = found[m] == t;
          if (seen)
            continue;
          const int* v = &w.triangle[3 * t];
          const TriangleClosestPoint cp =
              closest_point_on_triangle(q, w.vertex[v[0]], w.vertex[v[1]], w.vertex[v[2]]);
          if (norm2(cp.point - q) >= reach * reach)
            continue;
          if (n == max_wall_entries)
            return false;
          found[n++] = t;
        }
      }
  for (int m = 0; m < n; ++m)
    out.push(FoundEntry{found[m], old_slot ? find_old_entry(old, old_slot[i], found[m]) : -1});
  return true;
}

/// Largest distance slot i moved, in either frame, since its lists were built.
TUMBLER_HD_INLINE real displacement_since_build(
    int i, const ParticleView& p, const StepParameters& s, int periodic_z, real period_z) {
  Vec3 d = p.position[i] - p.position_at_build[i];
  d.z = periodic_delta(d.z, periodic_z, period_z);
  Vec3 e = to_shell_frame(s, p.position[i]) - p.shell_position_at_build[i];
  e.z = periodic_delta(e.z, periodic_z, period_z);
  const real a = norm2(d), b = norm2(e);
  return std::sqrt(a > b ? a : b);
}

// ---------------------------------------------------------------------------
// Forces
// ---------------------------------------------------------------------------

/// The contacts of slot i's pairs (its row of the particle list: each pair once, partner j > i):
/// the force and torque on i are added to `force`, `torque`; those on j are stored with the
/// entry (PairReactionView) for j to gather. The pair's forces are exact negatives, and the
/// levers to the contact point in the middle of the overlap add up to the distance, so the
/// pair conserves linear and angular momentum exactly.
TUMBLER_HD_INLINE void particle_particle_forces(int i,
                                                const ParticleView& p,
                                                const CellGridView& g,
                                                const StepParameters& s,
                                                const NeighbourListView& list,
                                                const PairReactionView& reaction,
                                                const CollisionSpectrumView& spectrum,
                                                Vec3& force,
                                                Vec3& torque) {
  const Vec3 xi = p.position[i];
  const Vec3 vi = p.velocity[i];
  const Vec3 wi = p.spin[i];
  const real ri = p.radius[i];
  const real mi = p.mass[i];
  const int mat_i = p.material[i];
  for (int e = list.offset[i]; e < list.offset[i + 1]; ++e) {
    const int j = list.partner[e];
    Vec3 r = p.position[j] - xi;
    r.z = periodic_delta(r.z, g.periodic_z, g.period_z);
    const real rj = p.radius[j];
    const real d2 = norm2(r);
    const real reach = ri + rj;
    const int was_active = list.active[e];
    if (d2 >= reach * reach) {
      if (was_active) {
        // The last step's second half, with the velocity that parted them (contact_force.h).
        ContactHistory h = list.history[e];
        const Vec3 n = (real(1) / std::sqrt(d2)) * r;
        book_contact_end(h, (vi - p.velocity[j]) + cross(ri * wi + rj * p.spin[j], n), n, s.dt);
        record_collision(spectrum, pair_type_index(mat_i, p.material[j], s.material_count),
                         h.normal_dissipation, h.shear_dissipation);
        list.active[e] = 0;
      }
      continue;  // its partner gathers nothing from an entry out of contact
    }
    const real d = std::sqrt(d2);
    ContactKinematics k;
    k.normal = (real(1) / d) * r;
    k.overlap = reach - d;
    const real li = ri - real(0.5) * k.overlap, lj = rj - real(0.5) * k.overlap;
    k.relative_velocity = (vi - p.velocity[j]) + cross(li * wi + lj * p.spin[j], k.normal);
    k.relative_spin = wi - p.spin[j];
    k.effective_radius = ri * rj / (ri + rj);
    const real mj = p.mass[j];
    k.effective_mass = mi * mj / (mi + mj);
    const int mat_j = p.material[j];
    ContactHistory h = was_active ? list.history[e] : ContactHistory{};
    const ContactForce f =
        contact_force(s.model, s.pair[mat_i * s.material_count + mat_j], k, s.dt, h);
    list.history[e] = h;
    list.active[e] = 1;
    const Vec3 lever_torque = cross(k.normal, f.tangential);
    force += f.force;
    torque += li * lever_torque + f.rolling_torque;
    // j sees the normal -n and the tangential force -F_t: lj (-n) x (-F_t) = lj n x F_t, and
    // the rolling couple's reaction.
    reaction.force[e] = -f.force;
    reaction.torque[e] = lj * lever_torque - f.rolling_torque;
  }
}

/// Adds to slot j's force and torque what its pairs with lower slots in contact stored for it,
/// in entry order (`active`: the particle list's flags after this step's forces).
TUMBLER_HD_INLINE void gather_pair_reactions(
    int j, const PairReactionView& reaction, const int* active, Vec3& force, Vec3& torque) {
  const int first = reaction.incoming_start[j], last = reaction.incoming_start[j + 1];
  for (int k = first; k < last; ++k) {
    const int e = reaction.incoming[k];
    if (!active[e])
      continue;
    force += reaction.force[e];
    torque += reaction.torque[e];
  }
}

/// The inertial velocity of the wall at the closest point cp of triangle v (its vertex indices):
/// the shell's turn and the triangle's own deformation.
TUMBLER_HD_INLINE Vec3 wall_velocity(const StepParameters& s,
                                     const TriangleWallView& w,
                                     const int* v,
                                     const TriangleClosestPoint& cp) {
  const Vec3 point = rotate_z(cp.point, s.shell_cos, s.shell_sin);
  const Vec3 deformation = cp.w0 * w.vertex_velocity[v[0]] + cp.w1 * w.vertex_velocity[v[1]] +
                           cp.w2 * w.vertex_velocity[v[2]];
  return Vec3{-s.shell_omega * point.y, s.shell_omega * point.x, 0} +
         rotate_z(deformation, s.shell_cos, s.shell_sin);
}

/// All triangle-wall contact forces on slot i, with the smooth-wall rule, the hand-over of
/// a contact's history from one triangle to the next, the mill torque and (when asked) the
/// impulse on the triangle vertices and the wear of the triangles.
TUMBLER_HD_INLINE void particle_wall_forces(int i,
                                            const ParticleView& p,
                                            const TriangleWallView& w,
                                            const StepParameters& s,
                                            const NeighbourListView& list,
                                            const CollisionSpectrumView& spectrum,
                                            Vec3& force,
                                            Vec3& torque) {
  const int first = list.offset[i], last = list.offset[i + 1];
  if (first == last)
    return;
  const Vec3 xi = p.position[i];
  const Vec3 q = to_shell_frame(s, xi);
  const real ri = p.radius[i];
  const int mat_i = p.material[i];

  TriangleContactCandidate c[max_wall_contacts];
  int nc = 0;
  for (int e = first; e < last && nc < max_wall_contacts; ++e) {
    const int t = list.partner[e];
    const int* v = &w.triangle[3 * t];
    const Vec3 a = w.vertex[v[0]], b = w.vertex[v[1]], cc = w.vertex[v[2]];
    const TriangleClosestPoint cp = closest_point_on_triangle(q, a, b, cc);
    const WallContact o = w.triangle_one_sided && w.triangle_one_sided[t]
                              ? one_sided_contact(q, ri, a, b, cc, cp)
                              : two_sided_contact(q, ri, cp);
    if (!o.touching)
      continue;
    c[nc].normal = o.normal;
    c[nc].distance = o.distance;
    c[nc].closest = cp;
    c[nc].entry = e;
    c[nc].accepted = 0;
    ++nc;
  }
  select_smooth_wall_contacts(c, nc, s.contact_tolerance);

  // A contact that is new on this triangle takes over the history of one that just ended
  // on another triangle: the same collision gliding across a shared edge.
  for (int a = 0; a < nc; ++a) {
    if (!c[a].accepted || list.active[c[a].entry])
      continue;
    for (int e = first; e < last; ++e) {
      if (!list.active[e])
        continue;
      bool still = false;
      for (int b = 0; b < nc && !still; ++b)
        still = c[b].accepted && c[b].entry == e;
      if (still)
        continue;
      list.history[c[a].entry] = list.history[e];
      list.active[c[a].entry] = 1;
      list.active[e] = 0;
      break;
    }
  }
  const Vec3 vi = p.velocity[i];
  const Vec3 wi = p.spin[i];
  // Collisions that ended: the last step's second half of their dissipation (contact_force.h),
  // with the ball's velocity against the wall's at the triangle's closest point, then the books.
  for (int e = first; e < last; ++e) {
    if (!list.active[e])
      continue;
    bool still = false;
    for (int b = 0; b < nc && !still; ++b)
      still = c[b].accepted && c[b].entry == e;
    if (still)
      continue;
    ContactHistory h = list.history[e];
    const int t = list.partner[e];
    const int* v = &w.triangle[3 * t];
    const TriangleClosestPoint cp =
        closest_point_on_triangle(q, w.vertex[v[0]], w.vertex[v[1]], w.vertex[v[2]]);
    const Vec3 towards = cp.point - q;
    const real distance = std::sqrt(norm2(towards));
    if (distance > real(0)) {
      const Vec3 normal = rotate_z((real(1) / distance) * towards, s.shell_cos, s.shell_sin);
      const real lever = distance < ri ? distance : ri;
      const WallContactStart start = wall_contact_start(h, 1);
      book_contact_end(h, vi + cross(lever * wi, normal) - wall_velocity(s, w, v, cp), normal,
                       s.dt);
      if (w.wear) {  // the triangle's share, as the spectrum's
        add_wear(w, WallWearQuantity::normal_dissipation, t,
                 h.normal_dissipation - start.normal_dissipation);
        add_wear(w, WallWearQuantity::shear_dissipation, t,
                 h.shear_dissipation - start.shear_dissipation);
      }
    }
    record_collision(spectrum, pair_type_index(mat_i, w.triangle_material[t], s.material_count),
                     h.normal_dissipation, h.shear_dissipation);
    list.active[e] = 0;
  }

  for (int a = 0; a < nc; ++a) {
    if (!c[a].accepted)
      continue;
    const int t = list.partner[c[a].entry];
    const int* v = &w.triangle[3 * t];
    const TriangleClosestPoint& cp = c[a].closest;
    // Contact point and normal in the inertial frame; wall velocity there.
    const Vec3 point = rotate_z(cp.point, s.shell_cos, s.shell_sin);
    const Vec3 normal = rotate_z(c[a].normal, s.shell_cos, s.shell_sin);
    ContactKinematics k;
    k.normal = normal;
    // distance < 0: a centre behind a one-sided wall, pushed back with more than a radius.
    k.overlap = ri - c[a].distance;
    // The lever is the distance to the contact point on the wall surface (none from behind it).
    const real lever = c[a].distance > real(0) ? c[a].distance : real(0);
    k.relative_velocity = vi + cross(lever * wi, normal) - wall_velocity(s, w, v, cp);
    // The wall turns with the shell: rolling resistance acts on the spin relative to it.
    k.relative_spin = wi - Vec3{0, 0, s.shell_omega};
    k.effective_radius = ri;
    k.effective_mass = p.mass[i];
    const int mat_w = w.triangle_material[t];
    // After the hand-over above, so a contact gliding onto this triangle is no new impact.
    const int entry = c[a].entry;
    const int was_active = list.active[entry];
    ContactHistory h = was_active ? list.history[entry] : ContactHistory{};
    const WallContactStart start = wall_contact_start(h, was_active);
    const ContactForce f =
        contact_force(s.model, s.pair[mat_i * s.material_count + mat_w], k, s.dt, h);
    list.history[entry] = h;
    list.active[entry] = 1;
    if (w.wear)
      record_wall_wear(w, t, k, f, h, start, p.mass[i], s.dt);
    force += f.force;
    torque += lever * cross(normal, f.tangential) + f.rolling_torque;
    // The wall receives -f at `point` and the rolling couple's reaction: its torque about the
    // mill axis.
    p.wall_torque[i] += -(point.x * f.force.y - point.y * f.force.x) - f.rolling_torque.z;
    if (w.corner_impulse) {
      // Into this entry's own three corners (only this particle writes them): the solver sums
      // them onto the vertices in entry order (flush_corner_impulses), not by atomics in
      // whatever order the threads come, so the liner's load is the same on any thread count.
      const Vec3 j_shell = rotate_z(-s.dt * f.force, s.shell_cos, -s.shell_sin);
      Vec3* corner = &w.corner_impulse[3 * c[a].entry];
      corner[0] += cp.w0 * j_shell;
      corner[1] += cp.w1 * j_shell;
      corner[2] += cp.w2 * j_shell;
    }
  }
}

// A step's forces sum, whatever the backend, in one order: gravity and the external force (the
// slurry's), slot i's own pairs, its wall
// contacts, then the reactions its pairs with lower slots stored for it, in entry order. The
// reactions need every slot's pairs done, so a step takes two passes over the slots. The CPU
// takes the walls in the first pass, where the particle's data are at hand (in the second the
// steady pilot slice ran 6-11% slower on one thread); the GPU in the second, so that the pairs'
// kernel needs the registers of the pairs alone (the wall contacts' candidates would otherwise
// weigh on every pair's thread).

/// First pass: gravity and slot i's own pairs (partners j > i), and its wall contacts where
/// `with_walls`; stored in force[i], torque[i].
TUMBLER_HD_INLINE void compute_own_forces(int i,
                                          const ParticleView& p,
                                          const CellGridView& g,
                                          const TriangleWallView& w,
                                          const StepParameters& s,
                                          const NeighbourListView& particle_list,
                                          const PairReactionView& reaction,
                                          const NeighbourListView& wall_list,
                                          const CollisionSpectrumView& spectrum,
                                          bool with_walls) {
  Vec3 force = p.mass[i] * s.gravity;
  if (s.external_force)
    force += s.external_force[p.id[i]];
  Vec3 torque{0, 0, 0};
  particle_particle_forces(i, p, g, s, particle_list, reaction, spectrum, force, torque);
  if (with_walls)
    particle_wall_forces(i, p, w, s, wall_list, spectrum, force, torque);
  p.force[i] = force;
  p.torque[i] = torque;
}

/// Second pass, after every slot's first: adds slot i's wall contacts where `with_walls`, then the
/// reactions of its pairs with lower slots, to force[i], torque[i].
TUMBLER_HD_INLINE void complete_particle_forces(int i,
                                                const ParticleView& p,
                                                const TriangleWallView& w,
                                                const StepParameters& s,
                                                const NeighbourListView& particle_list,
                                                const PairReactionView& reaction,
                                                const NeighbourListView& wall_list,
                                                const CollisionSpectrumView& spectrum,
                                                bool with_walls) {
  if (!with_walls && reaction.incoming_start[i] == reaction.incoming_start[i + 1])
    return;
  Vec3 force = p.force[i];
  Vec3 torque = p.torque[i];
  if (with_walls)
    particle_wall_forces(i, p, w, s, wall_list, spectrum, force, torque);
  gather_pair_reactions(i, reaction, particle_list.active, force, torque);
  p.force[i] = force;
  p.torque[i] = torque;
}

/// Leapfrog (symplectic Euler) update of slot i:
/// v(t+dt/2) = v(t-dt/2) + dt F(t)/m, x(t+dt) = x(t) + dt v(t+dt/2); the same for spin.
TUMBLER_HD_INLINE void integrate_particle(
    int i, const ParticleView& p, const StepParameters& s, int periodic_z, real period_z) {
  const Vec3 v = p.velocity[i] + (s.dt / p.mass[i]) * p.force[i];
  const Vec3 w = p.spin[i] + (s.dt / p.inertia[i]) * p.torque[i];
  Vec3 x = p.position[i] + s.dt * v;
  if (periodic_z) {
    if (x.z >= period_z)
      x.z -= period_z;
    if (x.z < real(0))
      x.z += period_z;
  }
  p.velocity[i] = v;
  p.spin[i] = w;
  p.position[i] = x;
}

}  // namespace tumbler::charge
