#pragma once
/// @file run_options.h
/// The case file's Output subsection: what a run does besides the physics.

#include <string>

#include "tumbler/execution/backend.h"

namespace tumbler::coupling::cases {

class ParameterTree;

/// What a run does besides the physics.
struct RunOptions {
  std::string backend = "auto";  ///< cpu, cuda or auto (cuda when a device exists)
  std::string output_directory = "tumbler-output";
  double sample_interval = 0.01;  ///< torque/power sample [s]
  double field_interval = 0.01;   ///< polar-grid sample [s]
  double frame_interval = 0.1;    ///< ParaView frame [s]; 0: none
  /// A checkpoint of the run's whole state every so much simulated time [s] or wall time [s],
  /// and one at the end when either is set; 0: none.
  double checkpoint_interval = 0, checkpoint_wall_interval = 0;
  int radial_bins = 24, angular_bins = 72;
  bool plots = true;
  double useful_impact_energy = 2.5e-5;  ///< [J]
};

/// A Backend entry's choice ("cpu", "cuda", or "auto": CUDA when a device exists), given whether
/// one exists.
execution::Backend chosen_backend(const std::string& choice, bool device_available);

void declare_output(ParameterTree& prm);
/// Reads Output (Charge/Backend is read with the Charge subsection, into the same struct).
void parse_output(ParameterTree& prm, RunOptions& run);

}  // namespace tumbler::coupling::cases
