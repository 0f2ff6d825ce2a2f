#pragma once
/// @file mill_run.h
/// A mill run: settle, spin up, turn; measure power, collision spectra, the averaged charge field
/// and the energy balance, and with a deformable liner the lifter sensors, liner stress and wear;
/// write the HDF5 result, ParaView frames and plots.

#include <string>
#include <vector>

#include "tumbler/coupling/analysis/lifter_sensors.h"
#include "tumbler/coupling/analysis/slurry_distribution.h"
#include "tumbler/coupling/case/case_parameters.h"
#include "tumbler/coupling/exchange/liner_coupler.h"
#include "tumbler/coupling/signal/signal_compare.h"

namespace tumbler::coupling::app {

struct RunSummary {
  std::string result_file;
  double mean_power_full_length_W = 0;  ///< from the 2nd revolution on (all if fewer)
  double toe_deg = 0, shoulder_deg = 0;
  bool toe_found = false;
  long long particles = 0;
  double particle_steps_per_second = 0;
  // With a slurry (Slurry/Model = sph): the pulp's toe and shoulder (in the charge's band), where
  // it is, and its Mach number (largest speed over the sound speed).
  double slurry_toe_deg = 0, slurry_shoulder_deg = 0;
  bool slurry_toe_found = false;
  analysis::SlurryDistribution slurry_distribution;
  double slurry_mach = 0;
  // A deformable liner's run:
  bool coupled = false;
  int charge_steps_per_exchange = 0;
  double structure_time_step = 0;
  exchange::CouplingTimers timers;
  analysis::SignatureSummary signature;
  /// The signature's features over every complete passage of every sensor lifter at full speed.
  signal::RecordFeatures passage_features;
  /// The smallest Gauss-point det F the rubber reached at a sensor sample (1: undeformed, 0:
  /// inverted): the run's margin to a cell inverting.
  double least_volume_ratio = 1;
  /// The structure's step over the critical step of the most compressed state checked (0: none).
  double least_volume_ratio_step_ratio = 0;
  std::vector<double> energy_relative_residual;  ///< per completed revolution
  std::vector<double> revolution_power_W;        ///< mean net power, full length, per revolution
  std::vector<double> resident_memory_bytes;     ///< the process's, at the end of each revolution
};

/// Builds the model (throws CaseInputError naming file, line and parameter before any
/// file is written) and runs it. `progress`: draw a progress bar on stderr.
RunSummary run_mill(const cases::Case& c, bool progress);

/// Continues the run whose checkpoint (Output/Checkpoint interval) is at `checkpoint`: the case it
/// holds is built again, the run's state restored, and the run goes on to its end, writing its
/// result file whole (the records from the start). On the CPU the result is the uninterrupted
/// run's bit for bit. Throws CaseInputError for its case, std::runtime_error naming the file for a
/// checkpoint that cannot be read or does not fit the case.
RunSummary resume_mill(const std::string& checkpoint, bool progress);

}  // namespace tumbler::coupling::app
