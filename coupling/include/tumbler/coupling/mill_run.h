#pragma once
/// @file mill_run.h
/// A rigid-liner mill run: settle, spin up, turn; measure power, collision spectra and the
/// averaged charge field; write the HDF5 result, ParaView frames and plots.

#include <string>

#include "tumbler/coupling/case_parameters.h"

namespace tumbler::coupling {

struct RunSummary {
  std::string result_file;
  double mean_power_full_length_W = 0;  ///< from the 2nd revolution on (all if fewer)
  double toe_deg = 0, shoulder_deg = 0;
  bool toe_found = false;
  long long particles = 0;
  double particle_steps_per_second = 0;
};

/// Builds the model (throws CaseInputError naming file, line and parameter before any
/// file is written) and runs it. `progress`: draw a progress bar on stderr.
RunSummary run_mill(const Case& c, bool progress);

}  // namespace tumbler::coupling
