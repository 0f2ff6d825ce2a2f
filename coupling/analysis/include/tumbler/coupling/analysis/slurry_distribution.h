#pragma once
/// @file slurry_distribution.h
/// Where the pulp is in a turning mill, read off the time-averaged fields of the charge and the
/// pulp on the same polar grid: in the charge's bed (its voids), in its dilute part (the cascade
/// and the cataract), or beyond the charge (the pool at the toe and the pulp carried alone).

#include "tumbler/coupling/analysis/charge_field_average.h"

namespace tumbler::coupling::analysis {

/// Shares of the pulp's volume (summing to 1) and how full the bed's voids are.
struct SlurryDistribution {
  double bed_share = 0;  ///< in cells where the charge's solid fraction is at least half the bed's
  double dilute_share = 0;  ///< where it is between a tenth and a half of the bed's
  double pool_share = 0;    ///< where it is below a tenth of the bed's: no charge to speak of
  /// The pulp's volume over the voids' in the bed's cells: 1 fills them; the void filling at rest
  /// is Slurry/Void filling where the bed holds all of the pulp.
  double bed_saturation = 0;
  bool found = false;  ///< false: no pulp, or no sample
};

/// `bed_solid_fraction`: the charge's solid fraction at rest, 1 - Charge/Bed porosity. The two
/// fields must share their grid.
SlurryDistribution slurry_distribution(const ChargeFieldAverage& charge,
                                       const ChargeFieldAverage& pulp,
                                       double bed_solid_fraction);

}  // namespace tumbler::coupling::analysis
