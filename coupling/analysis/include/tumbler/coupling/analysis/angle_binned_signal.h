#pragma once
/// @file angle_binned_signal.h
/// A sampled signal (the instrumented lifter's deflection, a section force, ...) accumulated
/// against the lifter angle in fixed-width bins, kept apart per revolution so that the
/// steady passages can be averaged and the start-up one left out.
///
/// Angles follow the sensor convention (meshes/angle_convention.h): 0 at the 9 o'clock position, growing with
/// the mill's rotation; the lifter passes the bottom at 90 and 3 o'clock at 180.
///
/// The angle given to add() is *unwrapped*: the lifter's angle at the sample time plus 360
/// for every revolution elapsed. Revolution r = floor(angle / 360); the angle within it is
/// angle - 360 r, in [0, 360). A run whose lifter starts at 15 deg and turns 3.5 times thus
/// gives revolutions 0 (the start-up passage), 1, 2 and 3 (half of one).
///
/// Averaging is two-level: the samples of one revolution that fall in a bin are averaged
/// first, and the profile then treats each revolution's bin mean as one observation. A
/// revolution sampled more densely (a smaller time step) therefore does not weigh more, and
/// the spread is the revolution-to-revolution variation, not the within-bin scatter.

#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace tumbler::coupling::analysis {

/// Statistics of a binned signal over a set of revolutions, one entry per bin. Every
/// statistic is over the per-revolution bin means; bins no revolution reached are NaN.
struct AngleProfile {
  std::vector<double> angle_deg;  ///< bin centres, in [0, 360)
  std::vector<double> mean;       ///< mean of the per-revolution bin means
  /// Standard deviation of the per-revolution bin means, population form (divides by the
  /// number of revolutions), so 0 where a single revolution reached the bin.
  std::vector<double> spread;
  std::vector<double> min;       ///< smallest per-revolution bin mean
  std::vector<double> max;       ///< largest per-revolution bin mean
  std::vector<int> revolutions;  ///< how many revolutions had a sample in the bin
  int revolutions_used = 0;      ///< revolutions taken that have a sample in any bin
};

class AngleBinnedSignal {
 public:
  /// Bins of `bin_width_deg` tile [0, 360); 360 must be a whole multiple of the width
  /// (to 1e-9 relative), else std::invalid_argument.
  explicit AngleBinnedSignal(double bin_width_deg = 1.0);

  /// Adds one sample. Samples whose angle or value is not finite are ignored, so a sensor
  /// dropout does not poison a bin.
  void add(double unwrapped_angle_deg, double value);

  std::size_t bin_count() const { return bin_count_; }
  double bin_width_deg() const { return bin_width_deg_; }
  /// Centre of bin i: (i + 0.5) * width.
  std::vector<double> bin_centres_deg() const;

  /// Number of distinct revolutions that received at least one sample.
  int revolutions_seen() const { return int(sums_.size()); }
  /// Lowest revolution index that received a sample (0 when none did). The start-up
  /// passage is this one; steady passages start at first_revolution_seen() + 1.
  int first_revolution_seen() const;

  /// Per-bin mean of one revolution; NaN in bins it did not reach (all NaN if unseen).
  std::vector<double> revolution_means(int revolution) const;

  /// Statistics over the revolutions r >= first_revolution (see AngleProfile).
  AngleProfile profile(int first_revolution) const;

  /// Shows a checkpoint's archive every member of the state (state_archive.h), for writing and
  /// reading alike.
  /// The sums of every revolution seen: their indices, then their bins one revolution after
  /// another.
  template <class Archive>
  void archive(Archive& a) {
    std::vector<int> revolutions;
    std::vector<BinSum> bins;
    for (const auto& [k, sums] : sums_) {
      revolutions.push_back(k);
      bins.insert(bins.end(), sums.begin(), sums.end());
    }
    a.plain("revolutions", revolutions);
    a.plain("bins", bins);
    if constexpr (Archive::reading) {
      if (bins.size() != revolutions.size() * bin_count_)
        throw std::runtime_error("checkpoint: " + std::to_string(bins.size()) + " bins for " +
                                 std::to_string(revolutions.size()) + " revolutions of " +
                                 std::to_string(bin_count_));
      sums_.clear();
      for (std::size_t r = 0; r < revolutions.size(); ++r)
        sums_[revolutions[r]].assign(bins.begin() + std::ptrdiff_t(r * bin_count_),
                                     bins.begin() + std::ptrdiff_t((r + 1) * bin_count_));
    }
  }

 private:
  struct BinSum {
    double sum = 0.0;
    int count = 0;
  };
  using RevolutionBins = std::vector<BinSum>;

  std::size_t bin_of(double angle_in_revolution_deg) const;

  double bin_width_deg_;
  std::size_t bin_count_;
  std::map<int, RevolutionBins> sums_;  ///< by revolution index
};

}  // namespace tumbler::coupling::analysis
