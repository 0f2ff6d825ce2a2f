#pragma once
/// @file signal_record.h
/// A sensor record in Tumbler's one documented format (docs/signals.md), the same columns in CSV
/// and HDF5:
///   header   `# key: value` lines: format, sensor, quantity, units, mill_diameter_m, speed_rpm,
///            sensor_angle_deg (the sensor's angle at shell angle 0, sensor convention),
///            angle_zero (what angle 0 means), load_sign (+1 where load reads positive, -1 where
///            it reads negative), then how the record was made (one key per DAQ step);
///   columns  time_s, revolution, shell_angle_deg, value.
/// The sensor's angle (0 at 9 o'clock, growing with the rotation, 90 at the bottom) is
/// sensor_angle_deg + shell_angle_deg.
///
/// A measured record is read in the same format or close to it: the columns by name in any
/// order (others ignored), and the angle from whichever it has:
///   - `lifter_angle_deg` (the sensor's own angle), with `revolution` or without (then a new
///     revolution starts where the angle wraps);
///   - `shell_angle_deg` and the header's sensor_angle_deg, with or without `revolution`;
///   - `time_s` and `trigger` (a pulse > 0.5 once per revolution, the shell at angle 0) and
///     the header's sensor_angle_deg: the angle is interpolated in time between successive
///     rising edges, so the speed may vary from one revolution to the next; samples before the
///     first edge and after the last are dropped.
/// `units` is required (signal_units.h); every error names the file and, for a bad row, its
/// line.

#include <string>
#include <utility>
#include <vector>

namespace tumbler::coupling::signal {

inline constexpr const char* kSignalFormat = "tumbler signal record 1";
inline constexpr const char* kAngleZero =
    "shell angle 0 at the once-per-revolution trigger; sensor angle = sensor_angle_deg + "
    "shell_angle_deg, 0 at 9 o'clock, growing with the rotation (90 at the bottom)";

struct SignalRecord {
  /// Header entries in file order (key, value); the known keys are read through the accessors.
  std::vector<std::pair<std::string, std::string>> header;
  std::vector<double> time, revolution, shell_angle_deg, value;
  /// The sensor's angle at each sample (sensor convention, in [0, 360)).
  std::vector<double> sensor_angle_deg;

  /// The header value of `key`; empty when absent.
  std::string get(const std::string& key) const;
  /// The header value of `key` as a number; NaN when absent; std::invalid_argument naming the
  /// key when it is not a number.
  double number(const std::string& key) const;
  void set(const std::string& key, const std::string& value);
};

/// Writes the record as CSV at `path`, under a temporary name renamed into place when complete.
void write_signal_csv(const std::string& path, const SignalRecord& record);

/// Reads a record (Tumbler's or a measured one; see the file comment). std::invalid_argument
/// naming the file and line for a malformed file: no header row, a column missing, a row of the
/// wrong width, a value that is not a number or is NaN, time not increasing, no trigger edges,
/// an unknown unit, or less than one whole revolution.
SignalRecord read_signal_csv(const std::string& path);

/// Fills sensor_angle_deg from shell_angle_deg and the header's sensor_angle_deg.
void set_sensor_angles(SignalRecord& record);

}  // namespace tumbler::coupling::signal
