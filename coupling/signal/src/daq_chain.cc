#include "tumbler/coupling/signal/daq_chain.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "number_text.h"
#include "tumbler/meshes/angle_convention.h"

namespace tumbler::coupling::signal {
namespace {

using detail::number;
using meshes::kPi;

/// The median spacing of increasing times; throws if they do not increase.
double median_interval(const std::vector<double>& t) {
  std::vector<double> dt;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!(t[i] > t[i - 1]))
      throw std::invalid_argument("sensor record: times do not increase at sample " +
                                  std::to_string(i) + " (" + number(t[i - 1]) + " s, then " +
                                  number(t[i]) + " s)");
    dt.push_back(t[i] - t[i - 1]);
  }
  std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
  return dt[dt.size() / 2];
}

/// Linear interpolation of (t, y) at increasing times `at`, all inside [t.front(), t.back()].
std::vector<double> interpolate(const std::vector<double>& t,
                                const std::vector<double>& y,
                                const std::vector<double>& at) {
  std::vector<double> out(at.size());
  std::size_t j = 0;
  for (std::size_t i = 0; i < at.size(); ++i) {
    while (j + 2 < t.size() && t[j + 1] < at[i])
      ++j;
    const double w = std::clamp((at[i] - t[j]) / (t[j + 1] - t[j]), 0.0, 1.0);
    out[i] = y[j] + w * (y[j + 1] - y[j]);
  }
  return out;
}

/// Standard normal deviates: Box-Muller on std::mt19937_64 (both fully specified, so a seed
/// gives the same sequence everywhere; std::normal_distribution is not specified).
class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : engine_(seed) {}
  double operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1;
    do
      u1 = double(engine_() >> 11) * 0x1.0p-53;
    while (u1 <= 0.0);
    const double u2 = double(engine_() >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2 * kPi * u2);
    has_spare_ = true;
    return r * std::cos(2 * kPi * u2);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace

std::vector<Biquad> butterworth_lowpass(int order, double cutoff_hz, double rate_hz) {
  if (order < 2 || order % 2 != 0 || !(cutoff_hz > 0) || !(cutoff_hz < 0.5 * rate_hz))
    throw std::invalid_argument(
        "butterworth_lowpass: needs an even order >= 2 and 0 < cutoff < "
        "rate / 2 (order " +
        std::to_string(order) + ", cutoff " + number(cutoff_hz) + " Hz, rate " + number(rate_hz) +
        " Hz)");
  // Pre-warped analogue cutoff over the bilinear transform's 2 fs: W = tan(pi fc / fs).
  const double w = std::tan(kPi * cutoff_hz / rate_hz), w2 = w * w;
  std::vector<Biquad> sections;
  for (int k = 1; k <= order / 2; ++k) {
    // The analogue prototype's pole pair k: s^2 + 2 zeta s + 1, zeta = sin((2k-1) pi / 2N).
    const double zeta = std::sin((2 * k - 1) * kPi / (2 * order));
    const double d = 1 + 2 * zeta * w + w2;
    sections.push_back({w2 / d, 2 * w2 / d, w2 / d, 2 * (w2 - 1) / d, (1 - 2 * zeta * w + w2) / d});
  }
  return sections;
}

std::vector<double> filter(const std::vector<Biquad>& sections, std::vector<double> x) {
  if (x.empty())
    return x;
  for (const Biquad& q : sections) {
    // At rest at x[0]: the states a constant input x0 leaves (unit DC gain, so y = x0).
    const double x0 = x[0];
    double z2 = (q.b2 - q.a2) * x0;
    double z1 = (q.b1 - q.a1) * x0 + z2;
    for (double& v : x) {
      const double in = v;
      const double y = q.b0 * in + z1;
      z1 = q.b1 * in - q.a1 * y + z2;
      z2 = q.b2 * in - q.a2 * y;
      v = y;
    }
  }
  return x;
}

void check_daq_settings(const DaqSettings& s, Dimension quantity, double field_rate_hz) {
  auto bad = [](const std::string& option, const std::string& range, double value) {
    throw std::invalid_argument(option + " must be " + range + " (got " + number(value) + ")");
  };
  const Unit unit = unit_named(s.units.empty() ? default_unit(quantity) : s.units, "--units");
  if (unit.dimension != quantity && unit.dimension != Dimension::voltage)
    throw std::invalid_argument("--units: '" + unit.name + "' is a unit of " +
                                to_string(unit.dimension) + ", the sensor records " +
                                to_string(quantity) + " (or give V with --gain)");
  if (unit.dimension == Dimension::voltage && !s.gain_given)
    throw std::invalid_argument("--gain: a record in V needs the sensor's gain [V per SI unit of " +
                                to_string(quantity) + "]");
  if (!std::isfinite(s.gain) || s.gain == 0)
    bad("--gain", "finite and not 0", s.gain);
  if (!std::isfinite(s.offset))
    bad("--offset", "finite", s.offset);
  if (!(s.sample_rate_hz >= 0) || !std::isfinite(s.sample_rate_hz))
    bad("--sample-rate", "> 0 [Hz] (0: the simulation's rate, " + number(field_rate_hz) + " Hz)",
        s.sample_rate_hz);
  const double fs = s.sample_rate_hz > 0 ? s.sample_rate_hz : field_rate_hz;
  if (s.filter_order != 0 && (s.filter_order < 2 || s.filter_order > 8 || s.filter_order % 2))
    bad("--filter-order", "0 (no filter) or even in 2-8", s.filter_order);
  if (s.filter_order != 0 && (!(s.cutoff_hz >= 0) || !(s.cutoff_hz < 0.5 * fs)))
    bad("--cutoff",
        "in [0, " + number(0.5 * fs) + ") Hz, under half the sample rate (0: 0.4 x " + number(fs) +
            " Hz)",
        s.cutoff_hz);
  if (!(s.noise_rms >= 0) || !std::isfinite(s.noise_rms))
    bad("--noise", ">= 0 [record unit]", s.noise_rms);
  if (s.adc_bits != 0 && (s.adc_bits < 4 || s.adc_bits > 32))
    bad("--adc-bits", "0 (no quantisation) or in 4-32", s.adc_bits);
  if (s.adc_bits != 0 && !(s.adc_range > 0 && std::isfinite(s.adc_range)))
    bad("--adc-range", "> 0 [record unit] with --adc-bits", s.adc_range);
}

DaqRecord acquire(const FieldSeries& field, Dimension quantity, const DaqSettings& s) {
  const std::size_t n = field.time.size();
  if (n < 2 || field.value.size() != n || field.shell_angle_deg.size() != n)
    throw std::invalid_argument(
        "sensor record: needs two or more samples of time, value and "
        "shell angle, got " +
        std::to_string(n) + ", " + std::to_string(field.value.size()) + ", " +
        std::to_string(field.shell_angle_deg.size()));
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(field.value[i]) || !std::isfinite(field.shell_angle_deg[i]))
      throw std::invalid_argument("sensor record: sample " + std::to_string(i) + " at " +
                                  number(field.time[i]) + " s is not finite");
  DaqRecord r;
  r.field_rate_hz = 1.0 / median_interval(field.time);
  check_daq_settings(s, quantity, r.field_rate_hz);
  r.unit = unit_named(s.units.empty() ? default_unit(quantity) : s.units, "--units");
  r.sample_rate_hz = s.sample_rate_hz > 0 ? s.sample_rate_hz : r.field_rate_hz;
  const int m = std::max(8, int(std::ceil(2 * r.field_rate_hz / r.sample_rate_hz)));
  r.internal_rate_hz = m * r.sample_rate_hz;

  // 1. Units, gain and offset.
  const double scale =
      r.unit.dimension == Dimension::voltage ? s.gain : s.gain / r.unit.si_per_unit;
  std::vector<double> value(n);
  for (std::size_t i = 0; i < n; ++i)
    value[i] = scale * field.value[i] + s.offset;

  // 2. The field on the internal grid, through the anti-alias filter.
  const double t0 = field.time.front(), duration = field.time.back() - t0;
  // The filter's grid held in memory: at most kMaxInternal samples (0.4 GB of doubles).
  constexpr double kMaxInternal = 5e7;
  if (duration * r.internal_rate_hz > kMaxInternal)
    throw std::invalid_argument(
        "--sample-rate: " + number(r.sample_rate_hz) + " Hz over the record's " + number(duration) +
        " s needs " + number(duration * r.internal_rate_hz) +
        " samples at the filter's internal rate (" + number(r.internal_rate_hz) +
        " Hz), more than " + number(kMaxInternal) + "; sample slower or take a shorter run");
  const std::size_t internal = std::size_t(std::floor(duration * r.internal_rate_hz)) + 1;
  std::vector<double> at(internal);
  for (std::size_t i = 0; i < internal; ++i)
    at[i] = t0 + double(i) / r.internal_rate_hz;
  std::vector<double> fine = interpolate(field.time, value, at);
  std::ostringstream d;
  d << "gain: value [" << r.unit.name << "] = " << number(scale) << " x field [SI] + "
    << number(s.offset) << "\n";
  if (s.filter_order > 0) {
    r.cutoff_hz = s.cutoff_hz > 0 ? s.cutoff_hz : 0.4 * r.sample_rate_hz;
    fine = filter(butterworth_lowpass(s.filter_order, r.cutoff_hz, r.internal_rate_hz), fine);
    d << "anti_alias: Butterworth low-pass, order " << s.filter_order << ", -3 dB at "
      << number(r.cutoff_hz) << " Hz (causal; run at " << number(r.internal_rate_hz) << " Hz)\n";
  } else {
    d << "anti_alias: none\n";
  }

  // 3. Sampling; 4. noise; 5. the ADC.
  Gaussian gaussian(s.seed);
  const double q = s.adc_bits > 0 ? 2 * s.adc_range / std::ldexp(1.0, s.adc_bits) : 0;
  const double lowest = -std::ldexp(1.0, s.adc_bits - 1), highest = -lowest - 1;
  for (std::size_t i = 0; i < internal; i += m) {
    r.time.push_back(at[i]);
    double v = fine[i] + (s.noise_rms > 0 ? s.noise_rms * gaussian() : 0.0);
    if (q > 0) {
      double code = std::nearbyint(v / q);
      if (code < lowest || code > highest) {
        ++r.clipped;
        code = std::clamp(code, lowest, highest);
      }
      v = code * q;
    }
    r.value.push_back(v);
  }
  d << "sample_rate_Hz: " << number(r.sample_rate_hz) << "\n";
  d << "simulation_rate_Hz: " << number(r.field_rate_hz) << " (the run's own sensor samples)\n";
  d << "noise_rms: " << number(s.noise_rms) << " " << r.unit.name << " (seed " << s.seed << ")\n";
  if (q > 0)
    d << "adc: " << s.adc_bits << " bits over +-" << number(s.adc_range) << " " << r.unit.name
      << " (step " << number(q) << ", " << r.clipped << " samples clipped)\n";
  else
    d << "adc: none\n";

  // 6. The trigger: revolution and shell angle within it.
  const std::vector<double> shell = interpolate(field.time, field.shell_angle_deg, r.time);
  for (double a : shell) {
    const double rev = std::floor(a / 360.0);
    r.revolution.push_back(rev);
    r.shell_angle_deg.push_back(a - 360.0 * rev);
  }
  d << "trigger: once per revolution at shell angle 0";
  r.description = d.str();
  return r;
}

}  // namespace tumbler::coupling::signal
