#include "tumbler/coupling/signal/signal_compare.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "tumbler/coupling/analysis/angle_binned_signal.h"

namespace tumbler::coupling::signal {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

FeatureSpread feature_spread(const std::vector<double>& x) {
  FeatureSpread s{kNaN, kNaN, int(x.size())};
  if (x.empty())
    return s;
  double sum = 0;
  for (double v : x)
    sum += v;
  s.mean = sum / x.size();
  if (x.size() > 1) {
    double ss = 0;
    for (double v : x)
      ss += (v - s.mean) * (v - s.mean);
    s.spread = std::sqrt(ss / (x.size() - 1));
  }
  return s;
}

namespace {

/// A circular profile read at angle a [deg] (1-degree bins, linear between centres).
double circular_at(const std::vector<double>& p, double a) {
  const double n = double(p.size());
  double x = std::fmod(a - 0.5, n);
  if (x < 0)
    x += n;
  const std::size_t i = std::size_t(x) % p.size(), j = (i + 1) % p.size();
  const double w = x - std::floor(x);
  return (1 - w) * p[i] + w * p[j];
}

/// The profile with NaN bins filled going round the circle (for alignment and shape only);
/// all zero when it has no value at all.
std::vector<double> gap_filled(std::vector<double> p) {
  if (!analysis::fill_gaps_circularly(p))
    p.assign(p.size(), 0.0);
  return p;
}

double pearson(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = double(x.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i] / n;
    my += y[i] / n;
  }
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0.0;
}

std::vector<double> shifted(const std::vector<double>& p, double shift_deg) {
  std::vector<double> out(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    out[i] = circular_at(p, i + 0.5 - shift_deg);
  return out;
}

}  // namespace

std::vector<double> unwrap_sensor_angle(const std::vector<double>& a) {
  std::vector<double> out(a.size());
  double turns = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (i > 0 && a[i] < a[i - 1] - 180.0)
      turns += 360.0;
    out[i] = a[i] + turns;
  }
  return out;
}

PassageProfiles passage_profiles(const std::vector<TurningSamples>& records, int first_turn) {
  PassageProfiles p;
  analysis::AngleBinnedSignal shape(1.0);
  p.angle_deg = shape.bin_centres_deg();
  for (const TurningSamples& r : records) {
    if (r.unwrapped_angle_deg.empty())
      continue;
    analysis::AngleBinnedSignal bins(1.0);
    for (std::size_t i = 0; i < r.value.size(); ++i)
      bins.add(r.unwrapped_angle_deg[i], r.value[i]);
    // Complete turns only: the record must reach within a bin of each end of the turn.
    const double front = r.unwrapped_angle_deg.front(), back = r.unwrapped_angle_deg.back();
    int first = int(std::floor(front / 360.0)), last = int(std::floor(back / 360.0));
    if (front - 360.0 * first >= 1.0)
      ++first;
    if (360.0 * (last + 1) - back >= 1.0)
      --last;
    for (int turn = first + first_turn; turn <= last; ++turn)
      p.passages.push_back(bins.revolution_means(turn));
  }
  return with_statistics(std::move(p));
}

PassageProfiles pool_passages(const std::vector<PassageProfiles>& parts) {
  PassageProfiles p;
  p.angle_deg = analysis::AngleBinnedSignal(1.0).bin_centres_deg();
  for (const PassageProfiles& part : parts)
    p.passages.insert(p.passages.end(), part.passages.begin(), part.passages.end());
  return with_statistics(std::move(p));
}

PassageProfiles with_statistics(PassageProfiles p) {
  const std::size_t n = p.angle_deg.size();
  p.mean.assign(n, kNaN);
  p.spread.assign(n, kNaN);
  for (std::size_t b = 0; b < n; ++b) {
    std::vector<double> v;
    for (const auto& passage : p.passages)
      if (std::isfinite(passage[b]))
        v.push_back(passage[b]);
    const FeatureSpread s = feature_spread(v);
    p.mean[b] = s.mean;
    p.spread[b] = s.spread;
  }
  return p;
}

RecordFeatures record_features(const PassageProfiles& p, double load_sign) {
  RecordFeatures f;
  auto oriented = [load_sign](std::vector<double> v) {
    for (double& x : v)
      x *= load_sign;
    return v;
  };
  f.passages = int(p.passages.size());
  if (p.passages.empty())
    return f;
  f.of_mean = analysis::extract_signature_features(p.angle_deg, oriented(p.mean));
  std::vector<double> toe, shoulder, peak, spacing;
  for (const auto& passage : p.passages) {
    const analysis::SignatureFeatures s =
        analysis::extract_signature_features(p.angle_deg, oriented(passage));
    if (!s.found)
      continue;
    toe.push_back(s.toe_deg);
    shoulder.push_back(s.shoulder_deg);
    peak.push_back(s.largest_peak_deg);
    if (std::isfinite(s.peak_spacing_deg))
      spacing.push_back(s.peak_spacing_deg);
  }
  f.toe = feature_spread(toe);
  f.shoulder = feature_spread(shoulder);
  f.largest_peak = feature_spread(peak);
  f.peak_spacing = feature_spread(spacing);
  return f;
}

std::string to_string(Calibration c) {
  switch (c) {
    case Calibration::least_squares:
      return "least-squares";
    case Calibration::baseline:
      return "baseline";
    case Calibration::none:
      return "none";
  }
  return "";
}

Calibration calibration_named(const std::string& name) {
  for (Calibration c : {Calibration::least_squares, Calibration::baseline, Calibration::none})
    if (to_string(c) == name)
      return c;
  throw std::invalid_argument("--calibration: '" + name +
                              "' is none of least-squares, baseline, none");
}

Comparison compare_records(const PassageProfiles& simulated,
                           double simulated_load_sign,
                           double simulated_si_per_unit,
                           const PassageProfiles& measured,
                           double measured_load_sign,
                           double measured_si_per_unit,
                           const CompareOptions& options) {
  if (simulated.passages.empty())
    throw std::invalid_argument("the simulated record has no complete passage of the sensor");
  if (measured.passages.empty())
    throw std::invalid_argument("the measured record has no complete passage of the sensor");
  if (!(options.max_shift_deg >= 0 && options.max_shift_deg <= 180))
    throw std::invalid_argument("--max-shift must be in [0, 180] deg");
  const bool same_dimension =
      std::isfinite(measured_si_per_unit) && std::isfinite(simulated_si_per_unit);
  if (options.calibration != Calibration::least_squares && !same_dimension)
    throw std::invalid_argument(
        "--calibration: the records are not in units of one quantity (a record in V?): only "
        "least-squares calibrates them");

  Comparison c;
  c.angle_deg = simulated.angle_deg;
  const std::vector<double> s = gap_filled(simulated.mean), m = gap_filled(measured.mean);

  // Alignment: the shift of largest |correlation| (its sign is the measured load sign when
  // none is given), refined by a parabola through the best whole-degree shift and its two
  // neighbours.
  const int reach = int(std::floor(options.max_shift_deg));
  std::vector<double> corr;
  for (int k = -reach; k <= reach; ++k)
    corr.push_back(pearson(s, shifted(m, k)));
  const double sign = std::isfinite(measured_load_sign)
                          ? measured_load_sign * simulated_load_sign
                          : (std::abs(*std::max_element(corr.begin(), corr.end())) >=
                                     std::abs(*std::min_element(corr.begin(), corr.end()))
                                 ? 1.0
                                 : -1.0);
  std::size_t best = 0;
  for (std::size_t i = 1; i < corr.size(); ++i)
    if (sign * corr[i] > sign * corr[best])
      best = i;
  double shift = double(int(best) - reach);
  if (best > 0 && best + 1 < corr.size()) {
    const double a = sign * corr[best - 1], b = sign * corr[best], d = sign * corr[best + 1];
    const double denom = a - 2 * b + d;
    if (denom < 0)
      shift += std::clamp(0.5 * (a - d) / denom, -0.5, 0.5);
  }
  c.shift_deg = shift;
  c.measured_load_sign =
      std::isfinite(measured_load_sign) ? measured_load_sign : sign * simulated_load_sign;
  const std::vector<double> ma = shifted(m, shift);

  c.simulated_features = record_features(simulated, simulated_load_sign);
  c.measured_features = record_features(measured, c.measured_load_sign);

  // Calibration: simulated ~ gain * measured + offset.
  const double unit_ratio = same_dimension ? measured_si_per_unit / simulated_si_per_unit : 1.0;
  if (options.calibration == Calibration::least_squares) {
    const double n = double(s.size());
    double mm = 0, ms = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      mm += ma[i] / n;
      ms += s[i] / n;
    }
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      sxy += (ma[i] - mm) * (s[i] - ms);
      sxx += (ma[i] - mm) * (ma[i] - mm);
    }
    if (!(sxx > 0))
      throw std::invalid_argument("the measured record is flat: no gain can be fitted");
    c.gain = sxy / sxx;
    c.offset = ms - c.gain * mm;
  } else {
    c.gain = unit_ratio;
    if (options.calibration == Calibration::baseline) {
      const double bs = simulated_load_sign * c.simulated_features.of_mean.baseline;
      const double bm = c.measured_load_sign * c.measured_features.of_mean.baseline;
      if (!std::isfinite(bs) || !std::isfinite(bm))
        throw std::invalid_argument("--calibration baseline: a record has no in-air baseline");
      c.offset = bs - c.gain * bm;
    }
  }
  double ss = 0, lo = s[0], hi = s[0];
  c.simulated = s;
  c.measured.resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    c.measured[i] = c.gain * ma[i] + c.offset;
    ss += (s[i] - c.measured[i]) * (s[i] - c.measured[i]);
    lo = std::min(lo, s[i]);
    hi = std::max(hi, s[i]);
  }
  c.rms = std::sqrt(ss / double(s.size()));
  c.correlation = pearson(s, c.measured);
  c.simulated_range = hi - lo;
  return c;
}

}  // namespace tumbler::coupling::signal
