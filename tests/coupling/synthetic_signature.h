#pragma once
// A synthetic lifter signature whose features are known (the signature and signal tests'
// input): a smooth trapezoid entering the charge at the toe and leaving it at the shoulder,
// with three lifter-bar peaks 30 deg apart. Angles in the sensor convention
// (meshes/angle_convention.h).

#include <cmath>
#include <utility>
#include <vector>

#include "tumbler/meshes/angle_convention.h"

namespace tumbler::test {

/// A trapezoid-like signature: baseline in the air, raised-cosine edges centred on the toe
/// and the shoulder, a plateau in the charge and Gaussian peaks on it.
struct SyntheticSignature {
  double toe_deg = 65.0;
  double shoulder_deg = 195.0;  // unwrapped: greater than toe_deg
  double edge_width_deg = 10.0;
  double baseline = 0.1;
  double plateau = 0.45;  // above baseline
  std::vector<std::pair<double, double>> peaks = {{105.0, 0.55}, {135.0, 0.35}, {165.0, 0.25}};
  double peak_sigma_deg = 6.0;

  /// Largest peak height above the baseline (on the plateau): the scale of the noise.
  double peak_height() const { return plateau + peaks.front().second; }

  double value_at(double angle_deg) const {
    // Position along the passage from the toe, in [-90, 270).
    const double along = meshes::wrap_degrees(angle_deg - toe_deg + 90.0) - 90.0;
    const double arc = shoulder_deg - toe_deg;
    double v = baseline + plateau * rise(along) * (1.0 - rise(along - arc));
    for (const auto& [at, height] : peaks) {
      const double d = along - meshes::wrap_degrees(at - toe_deg);
      v += height * std::exp(-d * d / (2.0 * peak_sigma_deg * peak_sigma_deg));
    }
    return v;
  }

  SyntheticSignature rotated(double by_deg) const {
    SyntheticSignature r = *this;
    r.toe_deg += by_deg;
    r.shoulder_deg += by_deg;
    for (auto& peak : r.peaks)
      peak.first = meshes::wrap_degrees(peak.first + by_deg);
    return r;
  }

 private:
  double rise(double x) const {
    const double half = 0.5 * edge_width_deg;
    if (x <= -half)
      return 0.0;
    if (x >= half)
      return 1.0;
    return 0.5 * (1.0 + std::sin(meshes::kPi * x / edge_width_deg));
  }
};

}  // namespace tumbler::test
