#pragma once
/// @file liner_commands.h
/// `tumbler mesh` (the liner's volume mesh, its surface and quality) and `tumbler liner` (the
/// rubber liner on its own under a load case: static Newton or explicit dynamics).

#include <array>
#include <string>

#include "tumbler/coupling/case/case_parameters.h"

namespace tumbler::coupling::app {

/// Writes <Output/Directory>/liner_mesh.vtu (volume, material and lifter per cell) and
/// liner_surface.vtu (boundary faces with their ids, parts and lifters) and prints the counts and
/// quality. Returns the printed report.
std::string run_mesh_command(const cases::Case& c, bool print);

struct LinerRunSummary {
  double tip_deflection = 0;                 ///< sensor lifter, tangential, final state [m]
  double section_tangential = 0;             ///< [N]
  double section_radial = 0;                 ///< [N]
  double max_von_mises = 0;                  ///< final state [Pa]
  std::array<double, 3> max_von_mises_at{};  ///< where, shell frame [m]
  double peak_von_mises = 0;                 ///< largest over the run [Pa]
  double peak_tip_deflection = 0;            ///< largest |deflection| over the run, signed [m]
  double applied_force[3] = {0, 0, 0};
  double bolted_reaction[3] = {0, 0, 0};
  unsigned long long dofs = 0, cells = 0, steps = 0;
  double time_step = 0, critical_time_step = 0;
  std::string result_file;
};

/// Runs the Liner load case and writes <Output/Directory>/liner.h5, liner_frames/ (VTU) and
/// liner.pvd. Collective over MPI_COMM_WORLD; rank 0 prints and writes the HDF5 file.
LinerRunSummary run_liner(const cases::Case& c, bool print);

}  // namespace tumbler::coupling::app
