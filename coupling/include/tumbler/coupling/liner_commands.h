#pragma once
/// @file liner_commands.h
/// `tumbler mesh` (the liner's volume mesh, its surface and quality) and `tumbler liner` (the
/// rubber liner on its own under a load case: static Newton or explicit dynamics).

#include <string>

#include "tumbler/coupling/case_parameters.h"
#include "tumbler/meshes/hex_mesh.h"

namespace tumbler::coupling {

/// The liner's hexahedral mesh for a case: generated from the Liner profile with the Liner mesh
/// controls, or read from Liner mesh/Gmsh file.
meshes::HexMesh build_liner_mesh(const Case& c);

/// Writes <Output/Directory>/liner_mesh.vtu (volume, material and lifter per cell) and
/// liner_surface.vtu (boundary faces with their ids, parts and lifters) and prints the counts and
/// quality. Returns the printed report.
std::string run_mesh_command(const Case& c, bool print);

struct LinerRunSummary {
  double tip_deflection = 0;        ///< sensor lifter, tangential, final state [m]
  double section_tangential = 0;    ///< [N]
  double section_radial = 0;        ///< [N]
  double max_von_mises = 0;         ///< final state [Pa]
  double peak_von_mises = 0;        ///< largest over the run [Pa]
  double peak_tip_deflection = 0;   ///< largest |deflection| over the run, signed [m]
  double applied_force[3] = {0, 0, 0};
  double bolted_reaction[3] = {0, 0, 0};
  unsigned long long dofs = 0, cells = 0, steps = 0;
  double time_step = 0, critical_time_step = 0;
  std::string result_file;
};

/// Runs the Liner load case and writes <Output/Directory>/liner.h5, liner_frames/ (VTU) and
/// liner.pvd. Collective over MPI_COMM_WORLD; rank 0 prints and writes the HDF5 file.
LinerRunSummary run_liner(const Case& c, bool print);

}  // namespace tumbler::coupling
