#pragma once
/// @file liner_case.h
/// The case-file subsections of the deformable liner: Rubber, Insert, Liner mesh, Structure,
/// Shell, Liner load and Sensors, and what `tumbler mesh` and `tumbler liner` do with them.

#include <array>
#include <string>
#include <vector>

#include "tumbler/meshes/hex_mesh.h"
#include "tumbler/meshes/liner_hex_mesh.h"
#include "tumbler/structure/hyperelastic_material.h"
#include "tumbler/structure/liner_types.h"

namespace tumbler::coupling::cases {

class ParameterTree;

/// A load case for the liner on its own (no particles).
struct LinerLoadCase {
  enum class Analysis { static_solve, dynamic };
  enum class Kind { pressure, line_load };
  enum class Face { leading, trailing, top };
  Analysis analysis = Analysis::static_solve;
  Kind kind = Kind::pressure;
  Face face = Face::leading;
  unsigned lifter = 0;
  /// Pressure [Pa] on the chosen face, or line load [N/m along the axis] on the lifter's top
  /// edge on that side, pushing the lifter against the rotation for the leading face.
  double magnitude = 5e4;
  unsigned load_steps = 4;        ///< static: the load is applied in this many equal increments
  double duration = 0.05;         ///< dynamic: simulated time [s]
  double ramp_time = 0.0;         ///< dynamic: linear ramp of the load; 0: a step load [s]
  bool rotation = false;          ///< turning frame at the Mill's speed (centrifugal, Coriolis)
  bool gravity = true;            ///< gravity (rotating with the frame when turning)
  double frame_angle_deg = 90;    ///< sensor angle of the load case's lifter at t = 0 [deg]
  double frame_interval = 0.005;  ///< dynamic: VTU frames [s]; 0: first and last only
  double sample_interval = 1e-4;  ///< dynamic: time series [s]
};

/// Everything the structure needs from a case.
struct LinerStructureCase {
  std::array<structure::MaterialParameters, 3> materials;  ///< lifter, plate, steel
  std::string gmsh_file;  ///< empty: the mesh is generated from the Liner profile
  meshes::HexMeshControls mesh;
  bool full_length = false;  ///< mesh Mill/Full length instead of Mill/Length
  structure::StructureOptions options;
  /// Structure/Axial constraint = automatic: options.axial is plane strain, and a coupled run of a
  /// periodic charge slice makes it periodic (structure::AxialConstraint).
  bool axial_automatic = true;
  /// Structure/Backend: where a coupled run steps the liner, "cpu", "cuda", or "auto" (the
  /// charge's, Charge/Backend).
  std::string backend = "auto";
  LinerLoadCase load;
  unsigned sensor_lifter = 0;  ///< the first of sensor_lifters (`tumbler liner` uses it)
  /// Lifters whose sensors a coupled run records; empty: every lifter (Sensors/Lifters = all).
  std::vector<unsigned> sensor_lifters;
  double section_depth = 0.02;  ///< behind the plate surface [m]
  /// The virtual strain gauge in each sensor lifter: (u, v) in the lifter's own frame (u across,
  /// positive toward the leading face, i.e. along the rotation; v up from the plate surface) at
  /// the slice's middle, and its direction (radial: along the centre line; tangential: across).
  std::array<double, 2> strain_gauge_position{0.04, 0.01};
  bool strain_gauge_radial = true;
  /// Points of the first sensor lifter whose stress history is recorded, (u, v) as above.
  std::vector<std::array<double, 2>> stress_points{{0.045, 0.005}, {0.0, -0.02}};
  double sample_angle_deg =
      0.5;  ///< sensors are sampled every this much rotation at full speed [deg]
  /// Shell/Sensor positions: where the shell's sensors sit on its outer surface, each an
  /// accelerometer (radial, tangential), a hoop strain gauge and the load of the bolt there, as
  /// sensor angles at shell angle 0 [deg] (a lifter's convention: 0 at 9 o'clock, growing with the
  /// rotation). Only with options.shell.model = ring.
  std::vector<double> shell_sensor_angles_deg{0.0};
  double bolt_spacing_deg = 30.0;  ///< Shell/Bolt spacing: a bolt carries +-half of it [deg]
  /// Shell/Sample rate: the shell sensors' own cadence (whole exchanges nearest to it) [Hz].
  double shell_sample_rate = 5000.0;
};

void declare_liner_structure(ParameterTree& prm);
/// Reads the subsections; throws CaseError naming "Subsection/Entry" for a bad value. The mesh
/// controls' z-range is the slice [0, Mill/Length] (or the full length).
LinerStructureCase parse_liner_structure(ParameterTree& prm,
                                         double slice_length,
                                         double full_length);

}  // namespace tumbler::coupling::cases
