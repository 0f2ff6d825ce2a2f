#pragma once
/// @file signal_compare.h
/// Comparing two sensor records of a lifter signature (a simulated one and a measured one, or
/// two of either): each split into the sensor's passages, binned at 1 degree of the sensor's
/// angle, its features read per passage (their spread over passages) and off the per-angle mean
/// (signature_features.h); then the measured one aligned in angle to the simulated one,
/// calibrated for gain and offset, and the shapes compared.
///
/// Passages: a passage is one turn of the sensor from 0 deg (9 o'clock, in the air) to 360; the
/// first and last, which the record covers only in part, are dropped, and so are those before
/// `first_angle_deg` of the sensor's turning (start-up).
///
/// Orientation: features are read with load positive: value times `load_sign` (+1 where load
/// reads positive, -1 where it reads negative, as the lifter deflection does).

#include <string>
#include <vector>

#include "tumbler/coupling/analysis/signature_features.h"

namespace tumbler::coupling::signal {

/// A record's samples as the sensor turned: its unwrapped angle (sensor convention, + 360 per
/// turn) and the value.
struct TurningSamples {
  std::vector<double> unwrapped_angle_deg, value;
};

/// The sensor's unwrapped angle from its wrapped one (a turn counted where it falls by > 180).
std::vector<double> unwrap_sensor_angle(const std::vector<double>& sensor_angle_deg);

/// The passages of one or more sensors (pooled: a lifter's passages beside another's) binned.
struct PassageProfiles {
  std::vector<double> angle_deg;              ///< 1-degree bin centres
  std::vector<std::vector<double>> passages;  ///< per passage, NaN where it had no sample
  std::vector<double> mean, spread;           ///< over passages, per bin
};

/// The complete passages of each record, leaving out the first `first_turn` complete ones
/// (start-up).
PassageProfiles passage_profiles(const std::vector<TurningSamples>& records, int first_turn = 0);

/// Several records' passages as one set (realisations of a run side by side).
PassageProfiles pool_passages(const std::vector<PassageProfiles>& parts);

/// `p` with its per-bin mean and spread over its passages made afresh.
PassageProfiles with_statistics(PassageProfiles p);

/// Mean and standard deviation (divisor n - 1) of a feature over the passages where it was
/// found; NaN when none (spread NaN with one).
struct FeatureSpread {
  double mean, spread;
  int count = 0;
};
FeatureSpread feature_spread(const std::vector<double>& values);

struct RecordFeatures {
  analysis::SignatureFeatures of_mean;  ///< off the per-angle mean (load positive)
  FeatureSpread toe, shoulder, largest_peak, peak_spacing;
  int passages = 0;
};

RecordFeatures record_features(const PassageProfiles& p, double load_sign);

enum class Calibration {
  least_squares,  ///< gain and offset fitted: simulated = gain * measured + offset
  baseline,       ///< gain from the units, offset from the two in-air baselines (at rest)
  none            ///< gain from the units, offset 0
};
Calibration calibration_named(const std::string& name);  ///< std::invalid_argument if unknown
std::string to_string(Calibration c);                    ///< the name calibration_named reads

struct CompareOptions {
  Calibration calibration = Calibration::least_squares;
  double max_shift_deg = 30;  ///< the alignment searches shifts within +-this
};

/// How the measured record maps onto the simulated one.
struct Comparison {
  /// The measured record's angle + shift_deg lines up with the simulated one (the measured
  /// angle zero lies shift_deg behind): the circular shift of largest correlation, sub-degree.
  double shift_deg = 0;
  /// simulated ~ gain * measured + offset (simulated's unit; gain per measured unit).
  double gain = 1, offset = 0;
  double measured_load_sign = 1;  ///< as given, or the sign the correlation shows
  double correlation = 0;         ///< Pearson's, of simulated and calibrated measured, per bin
  double rms = 0;                 ///< of simulated - calibrated measured, after alignment
  double simulated_range = 0;     ///< max - min of the simulated per-angle mean
  std::vector<double> angle_deg, simulated, measured;    ///< per-angle means, measured aligned
                                                         ///< and calibrated
  RecordFeatures simulated_features, measured_features;  ///< each in its own angle
};

/// `measured_si_per_unit` and `simulated_si_per_unit` convert each record to SI where both are
/// of one dimension (then `none` and `baseline` take gain = their ratio); NaN where they are
/// not (a record in V): only least_squares calibrates such a record (std::invalid_argument
/// otherwise). `measured_load_sign` NaN: taken from the sign of the correlation.
Comparison compare_records(const PassageProfiles& simulated,
                           double simulated_load_sign,
                           double simulated_si_per_unit,
                           const PassageProfiles& measured,
                           double measured_load_sign,
                           double measured_si_per_unit,
                           const CompareOptions& options);

}  // namespace tumbler::coupling::signal
