#include "tumbler/coupling/analysis/slurry_distribution.h"

#include <stdexcept>

namespace tumbler::coupling::analysis {

SlurryDistribution slurry_distribution(const ChargeFieldAverage& charge,
                                       const ChargeFieldAverage& pulp,
                                       double bed_solid_fraction) {
  if (charge.radius_edges() != pulp.radius_edges() ||
      charge.angle_edges_deg() != pulp.angle_edges_deg())
    throw std::invalid_argument(
        "slurry_distribution: the charge's and the pulp's fields differ "
        "in their grids");
  SlurryDistribution d;
  if (charge.samples() == 0 || pulp.samples() == 0)
    return d;
  const std::vector<double> solid = charge.solid_fraction(), wet = pulp.solid_fraction();
  const int nr = int(charge.radius_edges().size()) - 1;
  const int na = int(charge.angle_edges_deg().size()) - 1;
  double bed = 0, dilute = 0, pool = 0, bed_voids = 0;
  for (int i = 0; i < nr; ++i) {
    const double area = charge.cell_area(i);
    for (int j = 0; j < na; ++j) {
      const std::size_t at = std::size_t(i) * std::size_t(na) + std::size_t(j);
      const double v = wet[at] * area;
      if (solid[at] >= 0.5 * bed_solid_fraction) {
        bed += v;
        bed_voids += (1 - solid[at]) * area;
      } else if (solid[at] >= 0.1 * bed_solid_fraction) {
        dilute += v;
      } else {
        pool += v;
      }
    }
  }
  const double total = bed + dilute + pool;
  if (!(total > 0))
    return d;
  d.bed_share = bed / total;
  d.dilute_share = dilute / total;
  d.pool_share = pool / total;
  d.bed_saturation = bed_voids > 0 ? bed / bed_voids : 0.0;
  d.found = true;
  return d;
}

}  // namespace tumbler::coupling::analysis
