#pragma once
/// @file result_sensors.h
/// The sensors of a coupled run's result file (its /sensors group, docs/outputs.md) as fields
/// for the sensor model, and records of either kind as the samples of a turning sensor.
///
/// A sensor is named `lifter_<k>/<quantity>` (quantity: deflection, contact_force,
/// contact_force_tangential, contact_force_radial, contact_force_leading, contact_force_top,
/// contact_force_trailing, section_force_tangential,
/// section_force_radial, strain), or `shell_<k>/<quantity>` for a shell sensor (quantity:
/// acceleration_radial, acceleration_tangential, hoop_strain, bolt_load); `lifter_<k>` alone is its
/// deflection, `shell_<k>` alone its radial acceleration, and `all` (or no name) every lifter's
/// deflection.

#include <string>
#include <vector>

#include "tumbler/coupling/io/result_reader.h"
#include "tumbler/coupling/signal/daq_chain.h"
#include "tumbler/coupling/signal/signal_compare.h"
#include "tumbler/coupling/signal/signal_record.h"

namespace tumbler::coupling::signal {

struct ResultSensorSetting {
  double mill_diameter_m, speed_rpm, full_speed_time_s;
};

struct ResultSensor {
  std::string name, quantity;  ///< "lifter_3/deflection", "deflection"
  FieldSeries field;           ///< SI; the shell's angle since the run's start
  double sensor_angle_deg;     ///< the sensor's angle at shell angle 0 (sensor convention)
  double load_sign;            ///< +1 where load reads positive, -1 where negative
};

/// The setting the result file records; std::invalid_argument naming the file when it has no
/// sensors (a rigid run) or lacks what a record needs (a file from an older Tumbler).
ResultSensorSetting result_sensor_setting(const io::ResultReader& result);

/// The sensor names asked for, expanded (see the file comment) and checked against the file;
/// std::invalid_argument naming the unknown one and the sensors there are.
std::vector<std::string> expand_sensor_names(const io::ResultReader& result,
                                             const std::vector<std::string>& requested);

ResultSensor read_result_sensor(const io::ResultReader& result, const std::string& name);

/// The sign load reads with: -1 for the deflection (the charge bends a lifter back), +1 for the
/// contact force (a magnitude); for the others, the sign of the largest excursion from the
/// record's median (the loaded part is where it departs most from its in-air level).
double load_sign_of(const std::string& quantity, const std::vector<double>& value);

/// A synthetic record of `sensor` in the documented format: the header from the run and the
/// sensor model, the columns from `daq`.
SignalRecord make_signal_record(const ResultSensor& sensor,
                                const ResultSensorSetting& setting,
                                const DaqRecord& daq,
                                const std::string& source);

/// The sensor's samples from `from_time` [s] on, in its unit `si_per_unit` (value / si_per_unit).
TurningSamples turning_samples(const ResultSensor& sensor, double from_time, double si_per_unit);
TurningSamples turning_samples(const SignalRecord& record);

}  // namespace tumbler::coupling::signal
