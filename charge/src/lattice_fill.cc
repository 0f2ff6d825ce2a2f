#include "tumbler/charge/lattice_fill.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>

namespace tumbler::charge {

std::vector<long long> class_counts(const std::vector<SizeClass>& classes, double total_mass) {
  std::vector<long long> n;
  for (const SizeClass& c : classes) {
    const double m = M_PI / 6.0 * c.diameter * c.diameter * c.diameter * c.density;
    n.push_back(std::llround(c.mass_fraction * total_mass / m));
  }
  return n;
}

FillResult lattice_fill(const FillRequest& r) {
  if (r.classes.empty())
    throw std::invalid_argument("lattice_fill: no size classes");
  double d_max = 0;
  for (const SizeClass& c : r.classes)
    d_max = std::max(d_max, c.diameter);
  const double s = d_max * r.gap_factor;
  const int nx = int(std::floor((r.box_max.x - r.box_min.x) / s));
  const int ny = int(std::floor((r.box_max.y - r.box_min.y) / s));
  const int nz = int(std::floor((r.box_max.z - r.box_min.z) / s));

  // Sites clear of the walls, lowest first (gravity is -y).
  std::vector<Vec3> sites;
  const double enclosing = 0.5 * std::sqrt(3.0) * s;
  for (int j = 0; j < ny; ++j)
    for (int k = 0; k < nz; ++k)
      for (int i = 0; i < nx; ++i) {
        const Vec3 c{real(r.box_min.x + (i + 0.5) * s), real(r.box_min.y + (j + 0.5) * s),
                     real(r.box_min.z + (k + 0.5) * s)};
        if (!r.fits || r.fits(c, enclosing))
          sites.push_back(c);
      }

  const std::vector<long long> count = class_counts(r.classes, r.total_mass);
  std::vector<int> per_site(r.classes.size());
  std::vector<int> site_class;
  for (std::size_t k = 0; k < r.classes.size(); ++k) {
    const int per_axis = std::max(1, int(std::floor(s / (r.classes[k].diameter * r.gap_factor))));
    per_site[k] = per_axis * per_axis * per_axis;
    const long long need = (count[k] + per_site[k] - 1) / per_site[k];
    site_class.insert(site_class.end(), std::size_t(need), int(k));
  }
  if (site_class.size() > sites.size()) {
    std::ostringstream msg;
    msg << "the charge does not fit: it needs " << site_class.size() << " lattice sites of " << s
        << " m but the mill holds " << sites.size()
        << "; lower the filling or the largest diameter";
    throw std::invalid_argument(msg.str());
  }
  std::mt19937 rng(r.seed);
  std::shuffle(site_class.begin(), site_class.end(), rng);

  // Each ball is moved at random within the slack of its sub-cell (it stays inside the sphere
  // of the sub-cell's width, so it overlaps neither a neighbour nor a wall): a lattice whose
  // layers lie exactly in planes z = const keeps a z-invariant mill's charge in independent
  // 2-D layers for ever, and the least bend of a wall (a deforming liner) then changes the run.
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  FillResult out;
  out.count_per_class.assign(r.classes.size(), 0);
  for (std::size_t at = 0; at < site_class.size(); ++at) {
    const int k = site_class[at];
    const SizeClass& c = r.classes[k];
    const int per_axis = int(std::lround(std::cbrt(double(per_site[k]))));
    const double sub = s / per_axis;
    for (int a = 0; a < per_axis; ++a)
      for (int b = 0; b < per_axis; ++b)
        for (int e = 0; e < per_axis; ++e) {
          if (out.count_per_class[k] == count[k])
            continue;
          const double slack = std::max(0.0, 0.5 * (sub - c.diameter)) / std::sqrt(3.0);
          const double jx = slack * unit(rng), jy = slack * unit(rng), jz = slack * unit(rng);
          const Vec3 x = sites[at] + Vec3{real((a + 0.5) * sub - 0.5 * s + jx),
                                          real((b + 0.5) * sub - 0.5 * s + jy),
                                          real((e + 0.5) * sub - 0.5 * s + jz)};
          out.position.push_back(x);
          out.radius.push_back(real(0.5 * c.diameter));
          out.density.push_back(real(c.density));
          out.material.push_back(c.material);
          out.mass += M_PI / 6.0 * c.diameter * c.diameter * c.diameter * c.density;
          ++out.count_per_class[k];
        }
  }
  return out;
}

}  // namespace tumbler::charge
