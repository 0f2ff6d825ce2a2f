#include "tumbler/coupling/analysis/angle_binned_signal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace tumbler::coupling::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::size_t bins_tiling_circle(double bin_width_deg) {
  if (!(bin_width_deg > 0.0) || bin_width_deg > 360.0)
    throw std::invalid_argument("AngleBinnedSignal: bin width must be in (0, 360] deg, got " +
                                std::to_string(bin_width_deg));
  const double count = std::round(360.0 / bin_width_deg);
  if (std::abs(count * bin_width_deg - 360.0) > 1e-9 * 360.0)
    throw std::invalid_argument(
        "AngleBinnedSignal: 360 deg is not a whole multiple of the bin "
        "width " +
        std::to_string(bin_width_deg) + " deg");
  return std::size_t(count);
}

/// Mean, population standard deviation, min and max of the values of one bin.
struct BinStatistics {
  double mean = kNaN, spread = kNaN, min = kNaN, max = kNaN;
};

BinStatistics statistics_of(const std::vector<double>& values) {
  BinStatistics s;
  if (values.empty())
    return s;
  double sum = 0.0;
  s.min = s.max = values.front();
  for (double v : values) {
    sum += v;
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  }
  s.mean = sum / double(values.size());
  // Two passes: the deflection sits on a large offset at times, where the one-pass
  // sum-of-squares formula loses the spread to cancellation.
  double squares = 0.0;
  for (double v : values)
    squares += (v - s.mean) * (v - s.mean);
  s.spread = std::sqrt(squares / double(values.size()));
  return s;
}

}  // namespace

AngleBinnedSignal::AngleBinnedSignal(double bin_width_deg)
    : bin_width_deg_(bin_width_deg), bin_count_(bins_tiling_circle(bin_width_deg)) {}

std::size_t AngleBinnedSignal::bin_of(double angle_in_revolution_deg) const {
  // Rounding can put an angle just below a whole revolution at exactly 360.
  const auto bin = std::size_t(angle_in_revolution_deg / bin_width_deg_);
  return std::min(bin, bin_count_ - 1);
}

void AngleBinnedSignal::add(double unwrapped_angle_deg, double value) {
  if (!std::isfinite(unwrapped_angle_deg) || !std::isfinite(value))
    return;
  const double revolution = std::floor(unwrapped_angle_deg / 360.0);
  const double within = std::max(0.0, unwrapped_angle_deg - 360.0 * revolution);
  RevolutionBins& bins = sums_[int(revolution)];
  if (bins.empty())
    bins.resize(bin_count_);
  BinSum& bin = bins[bin_of(within)];
  bin.sum += value;
  ++bin.count;
}

std::vector<double> AngleBinnedSignal::bin_centres_deg() const {
  std::vector<double> centres(bin_count_);
  for (std::size_t i = 0; i < bin_count_; ++i)
    centres[i] = (double(i) + 0.5) * bin_width_deg_;
  return centres;
}

int AngleBinnedSignal::first_revolution_seen() const {
  return sums_.empty() ? 0 : sums_.begin()->first;
}

std::vector<double> AngleBinnedSignal::revolution_means(int revolution) const {
  std::vector<double> means(bin_count_, kNaN);
  const auto found = sums_.find(revolution);
  if (found == sums_.end())
    return means;
  for (std::size_t i = 0; i < bin_count_; ++i) {
    const BinSum& bin = found->second[i];
    if (bin.count > 0)
      means[i] = bin.sum / bin.count;
  }
  return means;
}

AngleProfile AngleBinnedSignal::profile(int first_revolution) const {
  // Per bin, the means of the revolutions taken that reached it.
  std::vector<std::vector<double>> means_by_bin(bin_count_);
  AngleProfile p;
  for (auto it = sums_.lower_bound(first_revolution); it != sums_.end(); ++it) {
    ++p.revolutions_used;  // a revolution is stored only once it has a sample
    for (std::size_t i = 0; i < bin_count_; ++i) {
      const BinSum& bin = it->second[i];
      if (bin.count > 0)
        means_by_bin[i].push_back(bin.sum / bin.count);
    }
  }
  p.angle_deg = bin_centres_deg();
  p.mean.resize(bin_count_);
  p.spread.resize(bin_count_);
  p.min.resize(bin_count_);
  p.max.resize(bin_count_);
  p.revolutions.resize(bin_count_);
  for (std::size_t i = 0; i < bin_count_; ++i) {
    const BinStatistics s = statistics_of(means_by_bin[i]);
    p.mean[i] = s.mean;
    p.spread[i] = s.spread;
    p.min[i] = s.min;
    p.max[i] = s.max;
    p.revolutions[i] = int(means_by_bin[i].size());
  }
  return p;
}

}  // namespace tumbler::coupling::analysis
