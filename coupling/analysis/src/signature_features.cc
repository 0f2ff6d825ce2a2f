#include "tumbler/coupling/analysis/signature_features.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

namespace tumbler::coupling::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// 1.4826 * MAD is the standard deviation of normally distributed data.
constexpr double kMadToSigma = 1.4826;
constexpr std::size_t kMinBins = 16;

double wrap_degrees(double angle) {
  double wrapped = std::fmod(angle, 360.0);
  if (wrapped < 0.0)
    wrapped += 360.0;
  return wrapped >= 360.0 ? 0.0 : wrapped;  // -1e-17 + 360 rounds to 360
}

std::string format_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

/// A signal on n uniform bins round the circle, indexed by any integer (taken modulo n).
/// Positions between bins are "bin coordinates": u = k is the centre of bin k mod n, and
/// u grows with the angle without wrapping, so passage order is the order of u.
class CircularSignal {
 public:
  explicit CircularSignal(std::vector<double> values)
      : values_(std::move(values)), n_(long(values_.size())) {}
  double operator[](long k) const { return values_[std::size_t(((k % n_) + n_) % n_)]; }
  long size() const { return n_; }
  const std::vector<double>& values() const { return values_; }

 private:
  std::vector<double> values_;
  long n_;
};

/// Maps bin coordinates to angles.
struct BinGrid {
  double first_centre_deg;
  double bin_deg;
  double degrees(double u) const { return wrap_degrees(first_centre_deg + u * bin_deg); }
};

BinGrid uniform_grid_of(const std::vector<double>& angle_deg, std::size_t value_count) {
  const std::string where = "extract_signature_features: ";
  const std::size_t bins = angle_deg.size();
  if (bins != value_count)
    throw std::invalid_argument(where + std::to_string(bins) + " angles for " +
                                std::to_string(value_count) + " values");
  if (bins < kMinBins)
    throw std::invalid_argument(where + std::to_string(bins) + " bins; at least " +
                                std::to_string(kMinBins) + " needed");
  const BinGrid grid{angle_deg.front(), 360.0 / double(bins)};
  for (std::size_t i = 0; i < bins; ++i) {
    const double expected = grid.first_centre_deg + double(i) * grid.bin_deg;
    const double off = wrap_degrees(angle_deg[i] - expected + 180.0) - 180.0;
    if (!(std::abs(off) <= 0.01 * grid.bin_deg)) {
      const std::string bin = "bin " + std::to_string(i) + " at " + format_number(angle_deg[i]) +
                              " deg, expected " + format_number(wrap_degrees(expected));
      throw std::invalid_argument(where + "angles are not uniform bins covering the circle once (" +
                                  bin + ")");
    }
  }
  return grid;
}

/// Central weights of a quadratic Savitzky-Golay filter over 2m+1 bins (m >= 2; m < 2 is
/// the identity, as a quadratic through 3 points passes through them all).
std::vector<double> savitzky_golay_weights(long half_width) {
  if (half_width < 2)
    return {1.0};
  const double m = double(half_width);
  const double norm = (2 * m - 1) * (2 * m + 1) * (2 * m + 3);
  std::vector<double> w;
  for (long k = -half_width; k <= half_width; ++k)
    w.push_back(3.0 * (3 * m * m + 3 * m - 1 - 5.0 * double(k * k)) / norm);
  return w;
}

std::vector<double> smooth_circularly(const CircularSignal& s, const std::vector<double>& w) {
  const long half_width = long(w.size() / 2);
  std::vector<double> out(std::size_t(s.size()), 0.0);
  for (long i = 0; i < s.size(); ++i)
    for (long k = -half_width; k <= half_width; ++k)
      out[std::size_t(i)] += w[std::size_t(k + half_width)] * s[i + k];
  return out;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double at = std::clamp(q, 0.0, 1.0) * double(v.size() - 1);
  const std::size_t below = std::size_t(at);
  if (below + 1 >= v.size())
    return v.back();
  return v[below] + (at - double(below)) * (v[below + 1] - v[below]);
}

double median(std::vector<double> v) {
  return quantile(std::move(v), 0.5);
}

/// Per-bin noise sigma from the MAD of second differences of bins that were all measured.
/// A second difference of white noise has variance 6 sigma^2. 0 if too few bins to say.
double robust_noise_sigma(const CircularSignal& raw, const std::vector<bool>& measured) {
  const long n = raw.size();
  auto was_measured = [&](long k) { return measured[std::size_t(((k % n) + n) % n)]; };
  std::vector<double> second_differences;
  for (long k = 0; k < n; ++k)
    if (was_measured(k - 1) && was_measured(k) && was_measured(k + 1))
      second_differences.push_back(raw[k - 1] - 2.0 * raw[k] + raw[k + 1]);
  if (second_differences.size() < 8)
    return 0.0;
  const double centre = median(second_differences);
  for (double& d : second_differences)
    d = std::abs(d - centre);
  return kMadToSigma * median(second_differences) / std::sqrt(6.0);
}

/// Bins first .. first + length - 1 (bin coordinates, unwrapped), all above a level.
struct Run {
  long first = 0;
  long length = 0;
  long last() const { return first + length - 1; }
};

/// The longest circular run of bins strictly above `level`: length 0 if none is above,
/// length n if all are.
Run longest_run_above(const CircularSignal& s, double level) {
  const long n = s.size();
  long quiet = 0;  // start the scan just after a bin at or below the level
  while (quiet < n && s[quiet] > level)
    ++quiet;
  if (quiet == n)
    return {0, n};
  Run longest, current;
  for (long k = quiet + 1; k <= quiet + n; ++k) {
    if (s[k] > level) {
      if (current.length == 0)
        current.first = k;
      ++current.length;
      if (current.length > longest.length)
        longest = current;
    } else {
      current.length = 0;
    }
  }
  return longest;
}

/// Walks from bin `from` in `direction` (+1 or -1) until s is at or below `level`, at
/// most `max_steps` bins, and returns where s crosses the level, interpolated linearly
/// between the last bin above and the first at or below it (from + direction * max_steps
/// if it never gets there; `from` itself if s is not above the level there).
double level_crossing(
    const CircularSignal& s, long from, int direction, double level, long max_steps) {
  if (!(s[from] > level))
    return double(from);
  for (long step = 1; step <= max_steps; ++step) {
    const long k = from + direction * step;
    if (s[k] <= level) {
      const double above = s[k - direction], below = s[k];
      const double t = (above - level) / (above - below);
      return double(k - direction) + direction * t;
    }
  }
  return double(from + direction * max_steps);
}

/// Prominence of the local maximum at bin k: its value above the higher of the lowest
/// points on either side before the signal rises above it again (or round the circle).
double prominence_at(const CircularSignal& s, long k) {
  auto lowest_towards = [&](int direction) {
    double lowest = s[k];
    for (long step = 1; step < s.size(); ++step) {
      const double v = s[k + direction * step];
      if (v > s[k])
        break;
      lowest = std::min(lowest, v);
    }
    return lowest;
  };
  return s[k] - std::max(lowest_towards(-1), lowest_towards(+1));
}

struct Peak {
  double position;  ///< bin coordinate, unwrapped within the run
  double height;    ///< above the baseline
};

/// The parabola through bins k-1, k, k+1: its vertex position and value.
Peak refine_by_parabola(const CircularSignal& s, long k, double baseline) {
  const double left = s[k - 1], centre = s[k], right = s[k + 1];
  const double curvature = left - 2.0 * centre + right;
  double offset = 0.0;
  if (curvature < 0.0)
    offset = std::clamp(0.5 * (left - right) / curvature, -0.5, 0.5);
  const double top = centre - 0.25 * (left - right) * offset;
  return {double(k) + offset, top - baseline};
}

/// Local maxima inside the run with at least the given prominence, in passage order.
std::vector<Peak> prominent_peaks(const CircularSignal& s,
                                  const Run& run,
                                  double baseline,
                                  double min_prominence) {
  std::vector<Peak> peaks;
  for (long k = run.first; k <= run.last(); ++k) {
    // ">" on one side and ">=" on the other takes one bin of a flat top, not none.
    const bool local_maximum = s[k] > s[k - 1] && s[k] >= s[k + 1];
    if (local_maximum && prominence_at(s, k) >= min_prominence)
      peaks.push_back(refine_by_parabola(s, k, baseline));
  }
  return peaks;
}

double median_spacing(const std::vector<Peak>& peaks) {
  if (peaks.size() < 2)
    return kNaN;
  std::vector<double> spacing;
  for (std::size_t i = 1; i < peaks.size(); ++i)
    spacing.push_back(peaks[i].position - peaks[i - 1].position);
  return median(spacing);
}

/// The signal after steps 1-3: gap-filled, smoothed, with its noise.
struct PreparedSignal {
  CircularSignal smoothed;
  double noise;           ///< per-bin sigma of the raw signal
  double smoothed_noise;  ///< sigma of the smoothed signal
};

PreparedSignal prepare(std::vector<double> raw, double bin_deg, const SignatureFeatureOptions& o) {
  std::vector<bool> measured(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i)
    measured[i] = std::isfinite(raw[i]);
  fill_gaps_circularly(raw);
  const CircularSignal filled(std::move(raw));
  // Half width in bins; at most a quarter of the circle so the window never wraps on itself.
  const long half_width =
      std::min(std::lround((o.smoothing_window_deg / bin_deg - 1.0) / 2.0), filled.size() / 4);
  const std::vector<double> w = savitzky_golay_weights(half_width);
  const double weight_norm = std::sqrt(std::inner_product(w.begin(), w.end(), w.begin(), 0.0));
  const double noise = robust_noise_sigma(filled, measured);
  return {CircularSignal(smooth_circularly(filled, w)), noise, noise * weight_norm};
}

double maximum_of(const CircularSignal& s) {
  return *std::max_element(s.values().begin(), s.values().end());
}

/// Step 5's threshold for a given baseline.
double charge_threshold_for(const PreparedSignal& p,
                            double baseline,
                            const SignatureFeatureOptions& o) {
  return baseline + std::max(o.charge_threshold_noise * p.smoothed_noise,
                             o.charge_threshold_fraction * (maximum_of(p.smoothed) - baseline));
}

/// Median of the smoothed signal outside the run: the level of the quiet part. Keeps the
/// first guess where the quiet part is too short (under a tenth of the circle) to trust.
double quiet_baseline(const CircularSignal& s, const Run& run, double first_guess) {
  const long quiet_bins = s.size() - run.length;
  if (quiet_bins < s.size() / 10)
    return first_guess;
  std::vector<double> quiet;
  for (long k = run.last() + 1; k < run.first + s.size(); ++k)
    quiet.push_back(s[k]);
  return median(quiet);
}

/// Why a run is not a passage through the charge; empty if it is one.
std::string why_not_a_passage(
    const Run& run, long bins, double bin_deg, double threshold, const SignatureFeatureOptions& o) {
  if (run.length == 0)
    return "no part of the signal rises above the in-charge threshold " + format_number(threshold) +
           ": no passage through the charge (noise only?)";
  if (run.length == bins)
    return "the signal is above the in-charge threshold " + format_number(threshold) +
           " all round: no quiet (in-air) part to take the baseline from";
  if (double(run.length) * bin_deg < o.min_charge_arc_deg)
    return "the longest arc above the in-charge threshold " + format_number(threshold) + " is " +
           format_number(double(run.length) * bin_deg) + " deg, under " +
           format_number(o.min_charge_arc_deg) + " deg: a spike, not a passage";
  return {};
}

/// Steps 4-5: the arc in charge, and the baseline and threshold it was found with.
struct ChargeArc {
  Run run;
  double baseline, threshold;
};

ChargeArc find_charge_arc(const PreparedSignal& p,
                          double first_baseline,
                          const SignatureFeatureOptions& o) {
  const CircularSignal& s = p.smoothed;
  ChargeArc arc{{}, first_baseline, charge_threshold_for(p, first_baseline, o)};
  arc.run = longest_run_above(s, arc.threshold);
  if (arc.run.length == 0 || arc.run.length == s.size())
    return arc;
  // Again with the baseline of the whole quiet part, which a low quantile of noise is not.
  arc.baseline = quiet_baseline(s, arc.run, first_baseline);
  arc.threshold = charge_threshold_for(p, arc.baseline, o);
  arc.run = longest_run_above(s, arc.threshold);
  return arc;
}

/// Boundaries of one passage in bin coordinates, in passage order.
struct PassageBoundaries {
  double onset, toe, peak_start, peak_end, descent_start, shoulder, release;
};

PassageBoundaries passage_boundaries(const CircularSignal& s,
                                     const Run& run,
                                     double baseline,
                                     double threshold,
                                     const std::vector<Peak>& peaks,
                                     double largest_height,
                                     double smoothed_noise,
                                     const SignatureFeatureOptions& o) {
  const long n = s.size(), quiet_bins = n - run.length;
  PassageBoundaries b;
  b.toe = level_crossing(s, run.first, -1, threshold, quiet_bins);
  b.shoulder = level_crossing(s, run.last(), +1, threshold, quiet_bins);

  const double low_level =
      std::min(threshold, baseline + std::max(o.onset_threshold_noise * smoothed_noise,
                                              o.onset_threshold_fraction * largest_height));
  b.onset = level_crossing(s, run.first, -1, low_level, quiet_bins);
  b.release = level_crossing(s, run.last(), +1, low_level, quiet_bins);
  if (b.release > b.onset + double(n)) {  // never back at the baseline: meet halfway
    const double middle = 0.5 * (b.release + b.onset + double(n));
    b.release = middle;
    b.onset = middle - double(n);
  }

  const Peak& toe_peak = peaks.front();
  const long toe_peak_bin = std::lround(toe_peak.position);
  const double peak_level = baseline + o.peak_level_fraction * toe_peak.height;
  b.peak_start = std::clamp(level_crossing(s, toe_peak_bin, -1, peak_level, n), b.toe, b.shoulder);
  b.peak_end =
      std::clamp(level_crossing(s, toe_peak_bin, +1, peak_level, n), b.peak_start, b.shoulder);
  b.descent_start = std::clamp(peaks.back().position, b.peak_end, b.shoulder);
  return b;
}

void set_segments(SignatureFeatures& f,
                  const PassageBoundaries& b,
                  long bins,
                  const BinGrid& grid) {
  const double air_middle = 0.5 * (b.release + b.onset + double(bins));
  const std::array<double, 8> edges = {
      air_middle - double(bins), b.onset,   b.toe,     b.peak_start, b.peak_end,
      b.descent_start,           b.release, air_middle};
  for (std::size_t k = 0; k < 7; ++k) {
    f.segment_start_deg[k] = grid.degrees(edges[k]);
    f.segment_end_deg[k] = grid.degrees(edges[k + 1]);
  }
}

void set_peaks(SignatureFeatures& f, const std::vector<Peak>& peaks, const BinGrid& grid) {
  for (const Peak& peak : peaks) {
    f.peak_deg.push_back(grid.degrees(peak.position));
    f.peak_height.push_back(peak.height);
  }
  const Peak& largest = *std::max_element(
      peaks.begin(), peaks.end(), [](const Peak& a, const Peak& b) { return a.height < b.height; });
  f.largest_peak_deg = grid.degrees(largest.position);
  f.largest_peak_height = largest.height;
  f.peak_spacing_deg = median_spacing(peaks) * grid.bin_deg;
}

double largest_height_in(const CircularSignal& s, const Run& run, double baseline) {
  double largest = 0.0;
  for (long k = run.first; k <= run.last(); ++k)
    largest = std::max(largest, s[k] - baseline);
  return largest;
}

}  // namespace

bool fill_gaps_circularly(std::vector<double>& v) {
  const long n = long(v.size());
  std::vector<long> finite;
  for (long i = 0; i < n; ++i)
    if (std::isfinite(v[std::size_t(i)]))
      finite.push_back(i);
  if (finite.empty())
    return false;
  for (std::size_t j = 0; j < finite.size(); ++j) {
    const long from = finite[j];
    // The next finite entry, one turn on for the last (the only one: itself).
    const long to = j + 1 < finite.size() ? finite[j + 1] : finite.front() + n;
    const double a = v[std::size_t(from)], b = v[std::size_t(to % n)];
    for (long k = from + 1; k < to; ++k)
      v[std::size_t(k % n)] = a + (b - a) * double(k - from) / double(to - from);
  }
  return true;
}

SignatureFeatures::SignatureFeatures()
    : toe_deg(kNaN),
      shoulder_deg(kNaN),
      largest_peak_deg(kNaN),
      largest_peak_height(kNaN),
      peak_spacing_deg(kNaN),
      baseline(kNaN),
      noise(kNaN),
      charge_threshold(kNaN) {
  segment_start_deg.fill(kNaN);
  segment_end_deg.fill(kNaN);
}

SignatureFeatures extract_signature_features(const std::vector<double>& angle_deg,
                                             const std::vector<double>& value,
                                             const SignatureFeatureOptions& o) {
  const BinGrid grid = uniform_grid_of(angle_deg, value.size());
  const long bins = long(value.size());
  SignatureFeatures f;
  if (std::none_of(value.begin(), value.end(), [](double v) { return std::isfinite(v); })) {
    f.message = "no finite value in the signal";
    return f;
  }
  // Coverage: the longest circular run of bins without a value. Features from a passage that
  // covered part of the circle would be read off the interpolation across the gap.
  long covered = 0, longest_gap = 0, run = 0;
  for (long i = 0; i < 2 * bins; ++i) {
    const bool finite = std::isfinite(value[std::size_t(i % bins)]);
    if (i < bins)
      covered += finite;
    run = finite ? 0 : run + 1;
    longest_gap = std::max(longest_gap, std::min(run, bins));
  }
  f.covered_fraction = double(covered) / double(bins);
  if (double(longest_gap) * grid.bin_deg > o.max_gap_deg) {
    f.message = "the passages cover " + std::to_string(covered) + " of the " +
                std::to_string(bins) + " bins, with a gap of " +
                std::to_string(int(std::lround(double(longest_gap) * grid.bin_deg))) +
                " deg (features need complete passages: no gap over " +
                std::to_string(int(std::lround(o.max_gap_deg))) + " deg)";
    return f;
  }
  const PreparedSignal p = prepare(value, grid.bin_deg, o);
  const CircularSignal& s = p.smoothed;
  f.noise = p.noise;
  f.smoothed = s.values();

  const double first_baseline = quantile(s.values(), o.baseline_quantile);
  if (!(maximum_of(s) > first_baseline)) {
    f.baseline = first_baseline;
    f.message = "the signal is flat";
    return f;
  }
  const ChargeArc arc = find_charge_arc(p, first_baseline, o);
  f.baseline = arc.baseline;
  f.charge_threshold = arc.threshold;
  f.message = why_not_a_passage(arc.run, bins, grid.bin_deg, arc.threshold, o);
  if (!f.message.empty())
    return f;

  const double largest_height = largest_height_in(s, arc.run, arc.baseline);
  const double min_prominence = std::max(o.min_peak_prominence_fraction * largest_height,
                                         o.min_peak_prominence_noise * p.smoothed_noise);
  const std::vector<Peak> peaks = prominent_peaks(s, arc.run, arc.baseline, min_prominence);
  if (peaks.empty()) {  // cannot happen for a run's maximum, but never index an empty list
    f.message = "no peak inside the arc above the in-charge threshold";
    return f;
  }
  set_peaks(f, peaks, grid);

  const PassageBoundaries b = passage_boundaries(s, arc.run, arc.baseline, arc.threshold, peaks,
                                                 largest_height, p.smoothed_noise, o);
  f.toe_deg = grid.degrees(b.toe);
  f.shoulder_deg = grid.degrees(b.shoulder);
  set_segments(f, b, bins, grid);
  f.found = true;
  return f;
}

}  // namespace tumbler::coupling::analysis
