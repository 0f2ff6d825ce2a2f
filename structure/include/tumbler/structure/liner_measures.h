#pragma once
/// @file liner_measures.h
/// What an instrumented liner measures, whichever model holds its state: lifter sensors (the tip
/// minus the true base, and the section force behind the lifter), point probes (strain gauges
/// and stress probes in the rubber), the stress summary over the liner, the running per-cell
/// stress maxima, and the explicit step's margin at the current deformation.
///
/// Two models implement it: the deal.II model (LinerModel: static solves, MPI-distributed runs)
/// and the explicit liner's measures (ExplicitLinerMeasures: a coupled run, no deal.II), each from
/// the same cell laws (hex_cell_kernel.h) and the same choice of sensor nodes and probe cells
/// (lifter_sensor_nodes, locate_in_hex below), so a reading does not depend on the model that
/// took it (tested to round-off). Plain C++: no deal.II here.

#include <cstdint>
#include <vector>

#include "tumbler/meshes/liner_profile.h"
#include "tumbler/structure/liner_types.h"

namespace tumbler::structure {

/// The sensor of one lifter, as the pilot mill's instrumented lifter measures it: two nodes, at
/// the tip and the true base of the lifter, and a section through the liner behind it.
struct LifterSensorDefinition {
  unsigned lifter = 0;
  Vector3 tip{}, base{};  ///< points in the shell frame; the nearest mesh vertices are used
  Vector3 tangential{};  ///< unit vector along which the deflection is measured (e_t of the lifter)
  Vector3 radial_inward{};  ///< unit vector along the lifter's centre line, toward the axis
  /// Section plane behind the lifter: the mesh's node layer at this radius [m] under the lifter's
  /// footprint; the force is what the rubber inside (radius < section radius) puts on the rest.
  double section_radius = 0.0;
  double footprint_half_angle =
      0.0;  ///< [rad] half the angle the section spans about the lifter's centre line
  double lifter_angle = 0.0;  ///< math angle of the lifter's centre line [rad]
};

struct LifterSensorReading {
  double deflection = 0.0;  ///< (u_tip - u_base) . tangential [m]
  Vector3 tip_displacement{}, base_displacement{};
  Vector3 section_force{};          ///< shell frame [N]
  double section_tangential = 0.0;  ///< section force along tangential [N]
  double section_radial = 0.0;      ///< along radial_inward [N]
  std::size_t section_nodes = 0;
};

/// A virtual strain gauge / stress probe at a point of the rubber (shell frame, reference
/// configuration).
struct PointProbeDefinition {
  Vector3 point{};      ///< reference position [m]
  Vector3 direction{};  ///< gauge direction (normalised here) in the reference configuration
};

struct PointProbeReading {
  /// Engineering normal strain along the gauge, |F d| - 1, F at the point (trilinear
  /// interpolation of u inside the cell).
  double strain = 0.0;
  /// Cauchy von Mises of the containing cell (the same cell average as the VTU output) [Pa].
  double von_mises = 0.0;
  double pressure = 0.0;   ///< -tr(sigma)/3 of that cell [Pa]
  Vector3 displacement{};  ///< u at the point [m]
};

/// The measures of a liner model at its current state (the shell frame throughout).
class LinerMeasures {
 public:
  virtual ~LinerMeasures() = default;

  virtual const ContactSurface& contact_surface() const = 0;
  /// Builds the sensor for a definition (lifter_sensor_nodes). Throws std::invalid_argument if the
  /// tip or base is farther than two of the largest cells' sizes from a mesh vertex, or the section
  /// catches no node.
  virtual unsigned add_lifter_sensor(const LifterSensorDefinition& definition) = 0;
  virtual LifterSensorReading read_lifter_sensor(unsigned sensor) const = 0;
  /// Finds the cell holding the point (lifter or plate rubber, not steel): the first in mesh order.
  /// Throws std::invalid_argument "... (x, y, z) is outside the rubber ..." when no rubber cell
  /// holds it (tolerance 1e-9 of the cell size in reference coordinates), or the direction is zero.
  virtual unsigned add_point_probe(const PointProbeDefinition& definition) = 0;
  virtual PointProbeReading read_point_probe(unsigned probe) const = 0;
  /// Over all cells, steel included. Throws InvertedElementError when a cell is inverted.
  virtual StressSummary stress_summary() const = 0;
  /// Running per-cell maxima of the cell von Mises and of the pressure magnitude |p| since the
  /// last reset, updated from the current state when called (a run's sensors call it at their
  /// sample interval).
  virtual void update_stress_maxima() = 0;
  virtual void reset_stress_maxima() = 0;
  /// Largest tracked von Mises since the reset and the reference centre of its cell
  /// (max_von_mises and max_von_mises_at; the energy fields stay 0).
  virtual StressSummary stress_maxima() const = 0;
  /// The critical step at the current state (StepMargin), with a contact spring [N/m] and dashpot
  /// [N s/m] on each contact-surface node. Cells whose Green strain stays below strain_floor
  /// (largest component magnitude at any Gauss point) keep their reference lambda_e.
  virtual StepMargin step_margin(double contact_stiffness_per_vertex = 0.0,
                                 double contact_damping_per_vertex = 0.0,
                                 double strain_floor = 1e-3) const = 0;
};

/// The sensor of lifter k of a profile-generated liner: tip and true base at axial position z, the
/// lifter's tangential and radial directions, and the section at the node layer nearest to
/// liner_radius + section_depth under the lifter's base. Throws std::invalid_argument naming
/// Sensors/Lifter or Sensors/Section depth.
LifterSensorDefinition lifter_sensor_definition(const meshes::LinerProfile& profile,
                                                unsigned k,
                                                double z,
                                                double section_depth);

/// The nodes and cells of a lifter sensor: the mesh vertices nearest to its tip and (in the tip's
/// axial layer) to its base, the vertices of the node layer nearest to the section radius under
/// the lifter's footprint (sorted), and the cells behind the lifter that the section bounds from
/// outside (every vertex at or inside the layer, one on it, the centre within the footprint).
struct LifterSensorNodes {
  std::uint32_t tip_vertex = 0, base_vertex = 0;
  std::vector<std::uint32_t> section_vertices;
  std::vector<std::uint32_t> inside_cells;  ///< indices into the cells given
};

/// The cells are given by their 8 mesh vertices each (cell_vertices, deal.II lexicographic order)
/// and reference centres; cell_size is the largest cell's size (the cube root of its volume), by
/// which a sensor point is judged to lie in the rubber. Throws std::invalid_argument as
/// LinerMeasures::add_lifter_sensor.
LifterSensorNodes lifter_sensor_nodes(const LifterSensorDefinition& definition,
                                      const std::vector<Vector3>& vertices,
                                      const std::vector<std::uint32_t>& cell_vertices,
                                      const std::vector<Vector3>& cell_center,
                                      double cell_size);

/// The unit-cell coordinates xi (clamped onto [0, 1]^3) of the point p in the trilinear cell with
/// vertices x (deal.II lexicographic order), or false when the cell does not hold p (within 1e-9
/// in unit-cell coordinates): the vertices' bounding box first, then Newton's method on the
/// trilinear map.
bool locate_in_hex(const double x[8][3], const Vector3& p, double xi[3]);

/// The normalised gauge direction of a probe; throws std::invalid_argument naming the probe's
/// point when it is zero or not finite.
Vector3 probe_direction(const PointProbeDefinition& definition);

}  // namespace tumbler::structure
