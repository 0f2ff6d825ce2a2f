#pragma once
/// @file daq_chain.h
/// The sensor model between a simulated field and a synthetic record: what a data-acquisition
/// system does to a sensor's signal, in the order it does it.
///   1. Units and gain: the field [SI] in the record's unit (a record in V: times the gain, V per
///      SI unit), times any further gain, plus an offset.
///   2. Anti-alias low-pass: a causal Butterworth filter of even order (an analogue filter's
///      magnitude and phase, so the record lags the field by the filter's group delay, as a real
///      one does), run at an internal rate of at least 8 x the sample rate and 2 x the field's
///      rate, on the field interpolated linearly between its samples.
///   3. Sampling at the sample rate (every m-th internal sample).
///   4. Noise: white, Gaussian, of a stated rms [record unit], from a seeded generator
///      (std::mt19937_64 and Box-Muller, so a seed gives the same record on every platform).
///   5. Quantisation: an ADC of `adc_bits` over +-`adc_range`, clipping outside.
///   6. The once-per-revolution trigger: at shell angle 0 the revolution count steps up and the
///      shell angle restarts at 0; each sample carries both.
/// A record's content above half the field's sample rate (Sensors/Sample angle at the mill's
/// speed) does not exist: the simulation never saw it.

#include <cstdint>
#include <string>
#include <vector>

#include "tumbler/coupling/signal/signal_units.h"

namespace tumbler::coupling::signal {

struct DaqSettings {
  std::string units;  ///< the record's unit; empty: default_unit of the quantity
  double gain = 1;    ///< with units V: V per SI unit (required); else a factor on the value
  double offset = 0;  ///< added after the gain [record unit]
  double sample_rate_hz = 0;  ///< 0: the field's own sample rate
  int filter_order = 4;       ///< Butterworth order, even, 2-8; 0: no anti-alias filter
  double cutoff_hz = 0;       ///< -3 dB frequency; 0: 0.4 x the sample rate
  double noise_rms = 0;       ///< [record unit]
  int adc_bits = 0;           ///< 0: no quantisation; else 4-32, with adc_range
  double adc_range = 0;       ///< full scale is +-adc_range [record unit]
  std::uint64_t seed = 1;
  bool gain_given = false;  ///< whether `gain` was set (a record in V needs it)
};

/// A simulated field as sampled by the run: times [s], values [SI], the shell's angle since the
/// run's start [deg, not wrapped].
struct FieldSeries {
  std::vector<double> time, value, shell_angle_deg;
};

/// A record as the system wrote it, and how it was made.
struct DaqRecord {
  std::vector<double> time, revolution, shell_angle_deg, value;
  Unit unit;
  double sample_rate_hz = 0, cutoff_hz = 0, internal_rate_hz = 0, field_rate_hz = 0;
  std::size_t clipped = 0;  ///< samples the ADC clipped
  std::string description;  ///< one line per step, for the record's header
};

/// One second-order section of a digital filter (transposed direct form II, a0 = 1).
struct Biquad {
  double b0, b1, b2, a1, a2;
};

/// The digital Butterworth low-pass of even `order` with -3 dB at `cutoff_hz` at `rate_hz`
/// (bilinear transform, cutoff pre-warped), as order/2 sections of unit DC gain.
std::vector<Biquad> butterworth_lowpass(int order, double cutoff_hz, double rate_hz);

/// Runs `x` through the sections, each starting at rest at x[0] (no start-up transient).
std::vector<double> filter(const std::vector<Biquad>& sections, std::vector<double> x);

/// Checks the settings against the field they will sample (its rate [Hz]); std::invalid_argument
/// naming the command-line option, its allowed range and the value.
void check_daq_settings(const DaqSettings& s, Dimension quantity, double field_rate_hz);

/// The record of `field` (a quantity of `quantity`'s dimension) as the system makes it. Throws
/// std::invalid_argument for a field of fewer than two samples, times not increasing, or settings
/// that check_daq_settings refuses.
DaqRecord acquire(const FieldSeries& field, Dimension quantity, const DaqSettings& settings);

}  // namespace tumbler::coupling::signal
