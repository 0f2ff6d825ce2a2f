#include "tumbler/coupling/analysis/charge_field_average.h"

#include <algorithm>
#include <cmath>

namespace tumbler::coupling::analysis {

ChargeFieldAverage::ChargeFieldAverage(double outer_radius,
                                       double length,
                                       int radial_bins,
                                       int angular_bins)
    : outer_(outer_radius),
      length_(length),
      nr_(radial_bins),
      na_(angular_bins),
      volume_(std::size_t(radial_bins) * angular_bins, 0.0),
      vr_(volume_.size(), 0.0),
      vt_(volume_.size(), 0.0) {
  for (int i = 0; i <= nr_; ++i)
    r_edges_.push_back(outer_ * i / nr_);
  for (int j = 0; j <= na_; ++j)
    a_edges_.push_back(360.0 * j / na_);
}

void ChargeFieldAverage::add_point(double x, double y, charge::Vec3 u, double volume) {
  const double r = std::hypot(x, y);
  if (r >= outer_)
    return;
  // Sensor angle: math angle - 180 deg, in [0, 360).
  double a = std::atan2(y, x) * 180.0 / M_PI - 180.0;
  a = std::fmod(a + 720.0, 360.0);
  const int i = std::min(nr_ - 1, int(r / outer_ * nr_));
  const int j = std::min(na_ - 1, int(a / 360.0 * na_));
  const double ux = x / std::max(r, 1e-12), uy = y / std::max(r, 1e-12);
  const std::size_t at = std::size_t(i) * na_ + j;
  volume_[at] += volume;
  vr_[at] += volume * (u.x * ux + u.y * uy);
  vt_[at] += volume * (-u.x * uy + u.y * ux);
}

void ChargeFieldAverage::add(const charge::ParticleSnapshot& p) {
  for (std::size_t k = 0; k < p.position.size(); ++k) {
    const double rad = p.radius[k];
    add_point(p.position[k].x, p.position[k].y, p.velocity_now[k],
              4.0 / 3.0 * M_PI * rad * rad * rad);
  }
  ++samples_;
}

void ChargeFieldAverage::add(const std::vector<charge::Vec3>& position,
                             const std::vector<charge::Vec3>& velocity,
                             double volume_each) {
  for (std::size_t k = 0; k < position.size(); ++k)
    add_point(position[k].x, position[k].y, velocity[k], volume_each);
  ++samples_;
}

double ChargeFieldAverage::cell_area(int ring) const {
  return M_PI * (r_edges_[ring + 1] * r_edges_[ring + 1] - r_edges_[ring] * r_edges_[ring]) / na_;
}

std::vector<double> ChargeFieldAverage::solid_fraction() const {
  std::vector<double> f(volume_.size(), 0.0);
  if (samples_ == 0)
    return f;
  for (int i = 0; i < nr_; ++i) {
    const double area = cell_area(i);
    for (int j = 0; j < na_; ++j)
      f[std::size_t(i) * na_ + j] = volume_[std::size_t(i) * na_ + j] / (area * length_ * samples_);
  }
  return f;
}

std::vector<double> ChargeFieldAverage::radial_velocity() const {
  std::vector<double> v(volume_.size(), 0.0);
  for (std::size_t k = 0; k < v.size(); ++k)
    v[k] = volume_[k] > 0 ? vr_[k] / volume_[k] : 0.0;
  return v;
}

std::vector<double> ChargeFieldAverage::tangential_velocity() const {
  std::vector<double> v(volume_.size(), 0.0);
  for (std::size_t k = 0; k < v.size(); ++k)
    v[k] = volume_[k] > 0 ? vt_[k] / volume_[k] : 0.0;
  return v;
}

ChargeFieldAverage::ToeShoulder ChargeFieldAverage::toe_and_shoulder(double r_inner,
                                                                     double r_outer) const {
  const std::vector<double> f = solid_fraction();
  std::vector<double> profile(na_, 0.0);
  std::vector<double> weight(na_, 0.0);
  for (int i = 0; i < nr_; ++i) {
    const double lo = std::max(r_edges_[i], r_inner), hi = std::min(r_edges_[i + 1], r_outer);
    if (hi <= lo)
      continue;
    const double w = (hi - lo) / (r_edges_[i + 1] - r_edges_[i]);
    for (int j = 0; j < na_; ++j) {
      profile[j] += w * f[std::size_t(i) * na_ + j];
      weight[j] += w;
    }
  }
  for (int j = 0; j < na_; ++j)
    profile[j] = weight[j] > 0 ? profile[j] / weight[j] : 0.0;
  const int peak = int(std::max_element(profile.begin(), profile.end()) - profile.begin());
  const double threshold = 0.5 * profile[peak];
  if (!(profile[peak] > 0))
    return {0, 0, false};
  const double width = 360.0 / na_;
  auto centre = [&](int j) { return (j + 0.5) * width; };
  auto wrap = [&](int j) { return (j % na_ + na_) % na_; };
  // Walk down in angle (towards the toe) and up (towards the shoulder) from the peak.
  int j = peak;
  int steps = 0;
  while (profile[wrap(j - 1)] >= threshold && steps++ < na_)
    --j;
  const double f_in = profile[wrap(j)], f_out = profile[wrap(j - 1)];
  const double toe = centre(j) - width * (f_in - threshold) / std::max(f_in - f_out, 1e-300);
  j = peak;
  steps = 0;
  while (profile[wrap(j + 1)] >= threshold && steps++ < na_)
    ++j;
  const double g_in = profile[wrap(j)], g_out = profile[wrap(j + 1)];
  const double shoulder = centre(j) + width * (g_in - threshold) / std::max(g_in - g_out, 1e-300);
  auto deg = [](double a) { return std::fmod(a + 720.0, 360.0); };
  return {deg(toe), deg(shoulder), true};
}

}  // namespace tumbler::coupling::analysis
