#include "tumbler/coupling/case/mill_case.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "tumbler/coupling/case/case_error.h"

namespace tumbler::coupling::cases {

bool inside_polygon(const std::vector<std::array<double, 2>>& p, double x, double y) {
  bool in = false;
  for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) {
    if ((p[i][1] > y) != (p[j][1] > y) &&
        x < (p[j][0] - p[i][0]) * (y - p[i][1]) / (p[j][1] - p[i][1]) + p[i][0])
      in = !in;
  }
  return in;
}

double distance_to_polygon(const std::vector<std::array<double, 2>>& p, double x, double y) {
  double best = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& a = p[i];
    const auto& b = p[(i + 1) % p.size()];
    const double ex = b[0] - a[0], ey = b[1] - a[1];
    double t = ((x - a[0]) * ex + (y - a[1]) * ey) / (ex * ex + ey * ey);
    t = std::clamp(t, 0.0, 1.0);
    const double dx = a[0] + t * ex - x, dy = a[1] + t * ey - y;
    best = std::min(best, dx * dx + dy * dy);
  }
  return std::sqrt(best);
}

namespace {

using charge::real;
using charge::Vec3;

std::string fmt_double(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// Shoelace area of a closed polygon.
double polygon_area(const std::vector<std::array<double, 2>>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& u = p[i];
    const auto& v = p[(i + 1) % p.size()];
    a += u[0] * v[1] - v[0] * u[1];
  }
  return 0.5 * a;
}

void check_case(const MillCase& c) {
  if (c.materials.empty())
    throw CaseError("Charge/Size classes", "the charge has no material");
  if (c.classes.empty())
    throw CaseError("Charge/Size classes", "the charge has no size class");
  double sum = 0;
  for (const ChargeSizeClass& k : c.classes) {
    if (!(k.diameter > 0))
      throw CaseError("Charge/Size classes",
                      "diameter " + fmt_double(k.diameter) + " m must be > 0");
    if (!(k.mass_fraction > 0))
      throw CaseError("Charge/Size classes",
                      "mass fraction " + fmt_double(k.mass_fraction) + " must be > 0");
    const bool known = std::any_of(c.materials.begin(), c.materials.end(),
                                   [&](const ChargeMaterial& m) { return m.name == k.material; });
    if (!known)
      throw CaseError("Charge/Size classes", "unknown material '" + k.material + "'");
    sum += k.mass_fraction;
  }
  if (std::abs(sum - 1.0) > 1e-3)
    throw CaseError("Charge/Size classes",
                    "mass fractions add up to " + fmt_double(sum) + "; they must add up to 1");
  if (!(c.slice_length > 0))
    throw CaseError("Mill/Length", "must be > 0");
  try {
    meshes::check_profile(c.profile);
  } catch (const meshes::ProfileError& e) {
    throw CaseError("Liner/" + e.parameter(), e.what());
  }
  double d_max = 0;
  for (const ChargeSizeClass& k : c.classes)
    d_max = std::max(d_max, k.diameter);
  const double gap = meshes::min_gap_between_lifters(c.profile);
  if (d_max >= gap)
    throw CaseError("Charge/Size classes", "the largest ball (" + fmt_double(d_max) +
                                               " m) does not fit the " + fmt_double(gap) +
                                               " m gap between lifters");
  double d_min = d_max;
  for (const ChargeSizeClass& k : c.classes)
    d_min = std::min(d_min, k.diameter);
  // A pair must be within reach of one periodic image only (the charge's cell search).
  const double reach = d_max + std::min(c.skin_fraction * d_min, c.largest_skin);
  if (c.periodic && !(c.slice_length > 2 * reach))
    throw CaseError("Mill/Length", "a periodic slice of " + fmt_double(c.slice_length) +
                                       " m must be longer than twice the largest diameter plus "
                                       "the skin (Charge/Skin): " +
                                       fmt_double(2 * reach) + " m");
}

}  // namespace

double critical_speed_rpm(double diameter, double ball_diameter) {
  return 42.3 / std::sqrt(diameter - ball_diameter);
}

namespace {

double density_of(const MillCase& c, const std::string& name) {
  for (const ChargeMaterial& mat : c.materials)
    if (mat.name == name)
      return mat.density;
  return 0.0;
}

int material_index(const MillCase& c, const std::string& name) {
  for (int k = 0; k < int(c.materials.size()); ++k)
    if (c.materials[k].name == name)
      return k;
  return -1;
}

/// The walls in the frame turning with the shell: the liner (its given surface, or the outline
/// extruded), end walls between end walls, the STL walls. Returns how many triangles face a
/// solid (liner, end walls): one-sided in the charge's contact; the STL walls after them are
/// two-sided sheets.
std::size_t build_walls(const MillCase& c, const meshes::SurfaceMesh* liner_surface, MillModel& m) {
  const double R = c.profile.liner_radius, L = c.slice_length;
  m.outline = meshes::make_outline(c.profile);
  const unsigned axial = std::max(1u, unsigned(std::ceil(L / c.axial_segment_length - 1e-9)));
  m.walls = liner_surface ? *liner_surface : meshes::extrude_outline(m.outline, 0.0, L, axial);
  m.liner_vertex_count = m.walls.vertex_count();
  const double r_shell = R + c.profile.plate_thickness;
  if (!c.periodic) {
    m.walls.append(meshes::end_wall_disc(r_shell, 0.0, true, c.profile.max_segment_length * 4));
    m.walls.append(meshes::end_wall_disc(r_shell, L, false, c.profile.max_segment_length * 4));
  }
  const std::size_t solid_wall_triangles = m.walls.triangles.size();
  if (!c.extra_wall_stl.empty()) {
    try {
      m.walls.append(meshes::read_stl(c.extra_wall_stl));
    } catch (const std::exception& e) {
      throw CaseError("Liner/Extra walls STL", e.what());
    }
  }
  return solid_wall_triangles;
}

/// The charge placed in the mill: its mass from the filling, solid volume J V (1 - porosity),
/// mass fractions f_k of densities rho_k: M = V_s / sum(f_k / rho_k).
charge::FillResult fill_charge(const MillCase& c, MillModel& m) {
  const double R = c.profile.liner_radius, L = c.slice_length;
  m.mill_volume = polygon_area(m.outline.points) * L;
  double specific_volume = 0;
  for (const ChargeSizeClass& k : c.classes)
    specific_volume += k.mass_fraction / density_of(c, k.material);
  const double total_mass = c.filling * m.mill_volume * (1 - c.bed_porosity) / specific_volume;

  charge::FillRequest fill;
  for (const ChargeSizeClass& k : c.classes)
    fill.classes.push_back(
        {k.diameter, k.mass_fraction, density_of(c, k.material), material_index(c, k.material)});
  fill.total_mass = total_mass;
  fill.box_min = Vec3{real(-R), real(-R), real(0)};
  fill.box_max = Vec3{real(R), real(R), real(L)};
  fill.seed = c.seed;
  const bool periodic = c.periodic;
  const auto& outline = m.outline.points;
  fill.fits = [&outline, periodic, L](const Vec3& x, double r) {
    if (!periodic && (x.z < r || x.z > L - r))
      return false;
    return inside_polygon(outline, x.x, x.y) && distance_to_polygon(outline, x.x, x.y) >= r;
  };
  charge::FillResult placed;
  try {
    placed = charge::lattice_fill(fill);
  } catch (const std::invalid_argument& e) {
    throw CaseError("Charge/Filling", "J = " + fmt_double(c.filling) + ": " + e.what());
  }
  m.count_per_class = placed.count_per_class;
  m.charge_mass = placed.mass;
  return placed;
}

/// Materials and pair tables: the particle materials, then the liner.
void build_materials(const MillCase& c, MillModel& m) {
  std::vector<charge::Material> materials;
  for (const ChargeMaterial& mat : c.materials) {
    charge::Material x;
    x.name = mat.name;
    x.density = mat.density;
    x.youngs_modulus = mat.youngs_modulus;
    x.poisson_ratio = mat.poisson_ratio;
    materials.push_back(x);
    m.material_names.push_back(mat.name);
  }
  charge::Material wall;
  wall.name = "liner";
  wall.youngs_modulus = c.liner_youngs_modulus;
  wall.poisson_ratio = c.liner_poisson_ratio;
  wall.is_wall = true;
  materials.push_back(wall);
  m.material_names.push_back("liner");
  const std::size_t n_all = materials.size();
  if (c.interactions.size() != n_all * n_all)
    throw CaseError("Charge", "the pair table does not cover every material pair");
  charge::ChargeSetup& s = m.setup;
  s.model = c.model;
  s.material_count = int(n_all);
  s.pair = charge::make_pair_table(materials, c.interactions, c.linear_normal_stiffness,
                                   c.linear_tangential_ratio);
}

/// The mill's speeds, the contact times of every pair of size classes and with the liner at the
/// impact speed, and the charge's time step from the shortest of them.
void choose_time_step(const MillCase& c, MillModel& m) {
  const double R = c.profile.liner_radius, g = 9.81;
  const std::size_t n_all = std::size_t(m.setup.material_count);
  const int liner = int(c.materials.size());  // the liner's material follows the particles'
  double d_mass_mean = 0;
  for (const ChargeSizeClass& k : c.classes)
    d_mass_mean += k.mass_fraction * k.diameter;
  charge::ChargeSetup& s = m.setup;
  m.critical_speed_rpm = critical_speed_rpm(2 * R, d_mass_mean);
  m.omega = c.fraction_of_critical * m.critical_speed_rpm * 2 * M_PI / 60;
  m.impact_speed = c.impact_speed > 0 ? c.impact_speed : m.omega * R + std::sqrt(2 * g * 2 * R);
  m.shortest_contact_time = std::numeric_limits<double>::max();
  m.rayleigh_time_step = std::numeric_limits<double>::max();
  for (const ChargeSizeClass& a : c.classes) {
    const int ia = material_index(c, a.material);
    const double ra = 0.5 * a.diameter;
    const double ma = M_PI / 6 * std::pow(a.diameter, 3) * density_of(c, a.material);
    m.rayleigh_time_step =
        std::min(m.rayleigh_time_step, charge::rayleigh_time_step(ra, density_of(c, a.material),
                                                                  c.materials[ia].youngs_modulus,
                                                                  c.materials[ia].poisson_ratio));
    m.shortest_contact_time =
        std::min(m.shortest_contact_time,
                 charge::contact_time(s.model, s.pair[ia * n_all + liner], ra, ma, m.impact_speed));
    for (const ChargeSizeClass& b : c.classes) {
      const int ib = material_index(c, b.material);
      const double rb = 0.5 * b.diameter;
      const double mb = M_PI / 6 * std::pow(b.diameter, 3) * density_of(c, b.material);
      m.shortest_contact_time =
          std::min(m.shortest_contact_time,
                   charge::contact_time(s.model, s.pair[ia * n_all + ib], ra * rb / (ra + rb),
                                        ma * mb / (ma + mb), m.impact_speed));
    }
  }
  m.stable_time_step = m.shortest_contact_time / c.min_steps_per_contact;
  if (c.time_step > 0) {
    if (c.time_step > m.stable_time_step)
      throw CaseError("Charge/Time step",
                      "Time step = " + fmt_double(c.time_step) + " s is above the stable step " +
                          fmt_double(m.stable_time_step) + " s (the shortest contact time " +
                          fmt_double(m.shortest_contact_time) + " s over " +
                          fmt_double(c.min_steps_per_contact) + " steps)");
    s.time_step = c.time_step;
  } else {
    s.time_step = m.shortest_contact_time / c.steps_per_contact;
  }
}

/// The charge solver's setup: the domain, gravity, the Verlet skin, the placed particles with
/// small random velocities, and the walls.
void set_charge_state(const MillCase& c,
                      const charge::FillResult& placed,
                      std::size_t solid_wall_triangles,
                      MillModel& m) {
  const double R = c.profile.liner_radius, L = c.slice_length, g = 9.81;
  const double r_shell = R + c.profile.plate_thickness;
  const int liner = int(c.materials.size());
  double d_min = 1e30, d_max = 0;
  for (const ChargeSizeClass& k : c.classes) {
    d_min = std::min(d_min, k.diameter);
    d_max = std::max(d_max, k.diameter);
  }
  charge::ChargeSetup& s = m.setup;
  s.gravity = Vec3{0, real(-g), 0};
  s.skin = std::min(c.skin_fraction * d_min, c.largest_skin);
  s.contact_tolerance = 1e-9 * R;
  s.periodic_z = c.periodic;
  s.domain_min = Vec3{real(-r_shell), real(-r_shell), real(0)};
  s.domain_max = Vec3{real(r_shell), real(r_shell), real(L)};
  s.position = placed.position;
  // Random initial velocities of 0.1 m/s (isotropic; they settle out in the settling time) mix
  // the lattice into a random packing while it falls.
  std::mt19937 rng(c.seed + 7919u);
  std::normal_distribution<double> gauss(0.0, 1.0);
  s.velocity.clear();
  for (std::size_t i = 0; i < placed.position.size(); ++i) {
    const double vx = gauss(rng), vy = gauss(rng), vz = gauss(rng);
    const double scale = 0.1 / std::max(1e-12, std::sqrt(vx * vx + vy * vy + vz * vz));
    s.velocity.push_back(Vec3{real(scale * vx), real(scale * vy), real(scale * vz)});
  }
  s.spin.assign(placed.position.size(), Vec3{0, 0, 0});
  s.radius = placed.radius;
  s.density = placed.density;
  s.material = placed.material;
  for (const auto& v : m.walls.vertices)
    s.wall_vertex.push_back(Vec3{real(v[0]), real(v[1]), real(v[2])});
  for (const auto& t : m.walls.triangles)
    for (int k = 0; k < 3; ++k)
      s.wall_triangle.push_back(int(t[k]));
  s.wall_triangle_material.assign(m.walls.triangles.size(), liner);
  s.wall_triangle_one_sided.assign(m.walls.triangles.size(), 0);
  std::fill_n(s.wall_triangle_one_sided.begin(), solid_wall_triangles, 1);
}

}  // namespace

MillModel build_mill_model(const MillCase& c, const meshes::SurfaceMesh* liner_surface) {
  check_case(c);
  MillModel m;
  const std::size_t solid_wall_triangles = build_walls(c, liner_surface, m);
  const charge::FillResult placed = fill_charge(c, m);
  build_materials(c, m);
  choose_time_step(c, m);
  set_charge_state(c, placed, solid_wall_triangles, m);
  return m;
}

}  // namespace tumbler::coupling::cases

namespace tumbler::coupling::cases {
MillCase pilot_mill_case() {
  MillCase c;
  c.materials = {{"steel", 7800, 1e8, 0.3}};
  c.classes = {{0.010, 1.0 / 3, "steel"}, {0.020, 1.0 / 3, "steel"}, {0.030, 1.0 / 3, "steel"}};
  charge::PairInteraction ball_ball{0.5, 0.5, 0.0}, ball_liner{0.5, 0.9, 0.0};
  c.interactions = {ball_ball, ball_liner, ball_liner, ball_ball};
  return c;
}
}  // namespace tumbler::coupling::cases
