#pragma once
/// @file signature_features.h
/// Features of a lifter signature: the lifter's deflection (or load) over one revolution
/// against the lifter angle. Read off it: the toe and shoulder of the charge, the peaks
/// (each lifter bar hitting the charge shows as one, about 30 deg apart in the pilot mill),
/// and the segments S1-S7 of the pilot mill's lifter sensor (docs/validation.md).
///
/// Angles follow the sensor convention (meshes/angle_convention.h): 0 at the 9 o'clock position, growing with rotation; the
/// lifter passes the bottom at 90 and 3 o'clock at 180. A typical signature is flat in the
/// air, rises where the lifter enters the charge at the toe (about 65-70 deg), peaks near
/// 75-105 deg, shows a series of smaller peaks and falls back where the lifter leaves the
/// charge at the shoulder (about 190-215 deg).
///
/// Input: one value per bin on uniform bins covering the circle (e.g. AngleProfile::mean
/// with its angle_deg), oriented so that load is positive: flip the sign first if the
/// sensor reads load as negative. Absolute level and unit do not matter.
///
/// Algorithm (every level below is in the signal's unit; "height" is above the baseline):
///  0. Coverage: a circular run of bins without a value longer than `max_gap_deg` means the
///     passages did not cover the circle: found = false, and `message` says how much they did.
///  1. Gaps: NaN bins are filled by linear interpolation between the nearest finite bins
///     on either side, going round the circle.
///  2. Smoothing: a circular Savitzky-Golay filter (quadratic, `smoothing_window_deg`
///     wide), which removes noise while keeping peak positions and heights far better
///     than a moving average of the same width. All features are read off the smoothed
///     signal s.
///  3. Noise: sigma = 1.4826 MAD(second differences of the raw bins) / sqrt(6), over
///     bins that were not NaN. A second difference removes the signal's slope and leaves
///     its curvature small next to the noise, and the MAD ignores the few bins at edges
///     and peaks, so this is the per-bin noise of the raw signal even where the signal
///     varies. The smoothed signal's noise, sigma_s = sigma * |filter weights|_2, sets
///     the noise floor of every threshold below.
///  4. Baseline, first guess: the `baseline_quantile` (0.25: the median of the lower half)
///     quantile of s, which lies in the quiet, in-air part as long as the lifter is in
///     the charge for less than about half a turn.
///  5. In charge: the longest circular run of bins where
///        s > threshold = baseline + max(charge_threshold_noise * sigma_s,
///                                       charge_threshold_fraction * (max s - baseline)).
///     The baseline is then refined to the median of s over all bins outside that run
///     (the whole quiet part, not biased low as a quantile of noise is), and the run is
///     found again with the refined threshold. No run, a run shorter than
///     `min_charge_arc_deg` (a spike) or a run round the whole circle: found = false and
///     `message` says which.
///  6. Toe and shoulder: where s crosses the threshold at the run's start and end,
///     linearly interpolated between bins to sub-degree.
///  7. Peaks: local maxima of s inside the run whose prominence (height above the higher
///     of the two lowest points reached before s climbs above the peak again, on either
///     side, as in scipy.signal.find_peaks) is at least
///        max(min_peak_prominence_fraction * (largest height in the run),
///            min_peak_prominence_noise * sigma_s).
///     Positions and heights are refined by a parabola through the peak bin and its
///     neighbours. Peaks are listed in passage order, from the toe on; the largest one
///     is reported apart, and peak_spacing_deg is the median of the angles between
///     successive peaks (NaN with fewer than two).
///  8. Onset and release: walking out of the run, where s falls to the low level
///        baseline + max(onset_threshold_noise * sigma_s,
///                       onset_threshold_fraction * largest height)
///     (capped at the threshold): the first departure from the baseline before the toe
///     and the return to it after the shoulder.
///
/// Segments (the pilot mill's segmentation, docs/validation.md), contiguous, in passage order, together covering the
/// circle exactly; segment k runs forward from segment_start_deg[k] to segment_end_deg[k]
/// = segment_start_deg[k+1], through 360 if need be, and may be empty (start == end):
///   S1 in the air          [middle of the air arc, onset)
///   S2 hits the charge     [onset, toe)          the rising edge; the toe ends it
///   S3 toe area            [toe, S4 start)       bending forward before the main peak
///   S4 peak bending        [S4 start, S4 end)    around the first peak (the toe peak),
///                          where s >= baseline + peak_level_fraction * its height
///   S5 through the charge  [S4 end, last peak)   where the other lifter bars show; empty
///                          when the toe peak is the only one
///   S6 take-off            [last peak, release)  the final descent; holds the shoulder
///   S7 leaving the charge  [release, middle of the air arc)
/// The air arc, from the release round to the next onset, is split at its middle between
/// S7 (the lifter rising back upright) and S1 (in the air before the next toe), since the
/// signal has no feature there to mark the change. All boundaries are clamped to passage
/// order, so onset <= toe <= S4 start <= S4 end <= S6 start <= shoulder <= release.
///
/// Every angle reported is in [0, 360). When the run passes through 0/360 the shoulder
/// (and peaks after it) read numerically smaller than the toe; they are still in passage
/// order.

#include <array>
#include <string>
#include <vector>

namespace tumbler::coupling::analysis {

struct SignatureFeatureOptions {
  /// Width of the Savitzky-Golay window. Keep it well under the peak spacing (30 deg in
  /// the pilot mill); 3 bins or fewer leave the signal as it is. Of the windows 7-13 deg
  /// tried on the tests' synthetic signatures (5% noise), 11 deg gave the smallest
  /// peak-position errors and the fewest noise bumps taken for peaks.
  double smoothing_window_deg = 11.0;
  /// First guess of the baseline: this quantile of the smoothed signal.
  double baseline_quantile = 0.25;
  /// "In charge" threshold: this fraction of the signal's range above the baseline ...
  double charge_threshold_fraction = 0.25;
  /// ... and at least this many smoothed-noise sigmas above it.
  double charge_threshold_noise = 5.0;
  /// Onset/release level: this fraction of the largest height above the baseline ...
  double onset_threshold_fraction = 0.05;
  /// ... and at least this many smoothed-noise sigmas above it.
  double onset_threshold_noise = 2.0;
  /// A peak counts if its prominence is at least this fraction of the largest height ...
  double min_peak_prominence_fraction = 0.1;
  /// ... and at least this many smoothed-noise sigmas: over a plateau of some 30 deg the
  /// smoothed noise alone spans about 4 sigma, so a lower floor takes noise for peaks.
  double min_peak_prominence_noise = 6.0;
  /// S4 is where the signal is at or above this fraction of the toe peak's height.
  double peak_level_fraction = 0.9;
  /// A shorter arc above the threshold is a spike, not a passage through the charge.
  double min_charge_arc_deg = 20.0;
  /// Features come from complete passages only: a longer circular run of bins without a
  /// value (passages that covered part of the circle) gives found = false, with the coverage
  /// in `message`. Shorter gaps (dropped samples) are interpolated; below the pilot mill's
  /// lifter spacing, a gap in the charge can hide at most one peak.
  double max_gap_deg = 25.0;
};

struct SignatureFeatures {
  bool found = false;
  std::string message;          ///< why not found; empty when found
  double covered_fraction = 0;  ///< of the bins that had a value

  double toe_deg;       ///< enters the charge: threshold crossing at the run's start
  double shoulder_deg;  ///< leaves the charge: threshold crossing at the run's end
  double largest_peak_deg;
  double largest_peak_height;  ///< above the baseline
  double peak_spacing_deg;     ///< median spacing of successive peaks; NaN if < 2 peaks
  std::vector<double> peak_deg, peak_height;  ///< in passage order; heights above baseline

  /// S1..S7 at index 0..6 (see the file comment).
  std::array<double, 7> segment_start_deg, segment_end_deg;

  // Filled whenever the input has finite values, also when not found, for diagnosis
  // (charge_threshold stays NaN for a flat signal).
  double baseline;               ///< level of the quiet (in-air) part
  double noise;                  ///< robust per-bin noise sigma of the raw signal
  double charge_threshold;       ///< absolute level above which the lifter counts in charge
  std::vector<double> smoothed;  ///< the gap-filled, smoothed signal the features are read off

  SignatureFeatures();  ///< not found; every angle and level NaN
};

/// Fills the non-finite entries of a circular profile by linear interpolation between the
/// nearest finite ones on either side, round the circle (step 1 above). False, and `values` as
/// it was, if there is no finite entry at all.
bool fill_gaps_circularly(std::vector<double>& values);

/// Features of one revolution's signature (see the file comment). `angle_deg` are the bin
/// centres: uniform, ascending, covering [0, 360) once (they may start anywhere and run
/// past 360). std::invalid_argument if the sizes differ, there are fewer than 16 bins or
/// the angles are not such a grid; a signal without a passage through the charge is not
/// an error: found = false with a message.
SignatureFeatures extract_signature_features(const std::vector<double>& angle_deg,
                                             const std::vector<double>& value,
                                             const SignatureFeatureOptions& options = {});

}  // namespace tumbler::coupling::analysis
