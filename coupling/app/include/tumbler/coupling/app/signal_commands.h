#pragma once
/// @file signal_commands.h
/// `tumbler signal` (synthetic sensor records of a coupled run) and `tumbler compare` (a
/// measured record against a simulated one). docs/signals.md is their manual.

#include <string>
#include <vector>

#include "tumbler/coupling/signal/daq_chain.h"
#include "tumbler/coupling/signal/signal_compare.h"

namespace tumbler::coupling::app {

struct SignalCommand {
  std::string result_file;
  std::vector<std::string> sensors;  ///< empty: every lifter's deflection
  signal::DaqSettings daq;
  std::string out_dir;   ///< empty: <result file without .h5>_signals
  bool partial = false;  ///< also a run not finished (its .partial file, or a stopped run's)
};

/// Writes each sensor's record as <out>/<lifter_k>_<quantity>.csv, all of them in
/// <out>/signals.h5 (one group per sensor, the header as attributes), and a PNG of each against
/// the sensor's angle; prints what it wrote. Throws std::invalid_argument for bad input before
/// writing anything.
void run_signal_command(const SignalCommand& command);

struct CompareCommand {
  /// Realisations of the simulated side (runs that differ only in their chaos), each a result
  /// file (.h5) or a record (.csv): their passages pooled, their spread run to run reported.
  std::vector<std::string> simulated;
  std::string measured;  ///< a record (.csv); empty: the simulated side's features alone
  std::string sensor;    ///< in a result file: which; empty: the measured header's, else lifter 0
  bool pool_lifters = false;  ///< the simulated passages of every lifter's record together
  bool partial = false;       ///< also runs not finished (their .partial files, or stopped runs')
  /// In result files: the passages from this many revolutions after full speed began on (the
  /// charge's first turns after the spin-up are not yet its steady motion).
  double skip_revolutions = 0;
  signal::CompareOptions options;
  std::string out_dir;  ///< empty: <measured without .csv>_compare (<first simulated>_features)
};

/// Prints the features of both sides with their spread over passages (and over realisations when
/// there are several; the difference's standard error then takes that spread) and their
/// differences, the alignment, calibration and shape measures; writes <out>/features.csv,
/// <out>/overlay.csv and <out>/overlay.png. Without a measured record, the simulated side's
/// features alone (<out>/features.csv). Throws std::invalid_argument for bad input.
void run_compare_command(const CompareCommand& command);

}  // namespace tumbler::coupling::app
