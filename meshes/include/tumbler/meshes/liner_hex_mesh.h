#pragma once
/// @file liner_hex_mesh.h
/// The hexahedral volume mesh of the rubber liner (every lifter and plate around the
/// circumference, over a slice or the full length), generated from the same LinerProfile as the
/// rigid walls of the charge solver, so the FE model and the DEM walls describe one liner.
///
/// Meshing scheme: block-structured and conforming. A quad mesh of the cross-section (shell frame
/// x, y) is extruded along z in n_z = ceil((z1 - z0) / axial_element_size) equal layers.
///
/// - Lifter k (lifter frame u, v of liner_profile.h, P = (R - v) e_r + u e_t) is a mapped grid of
///   n_u columns across and n_v rows up. Rows are lines of constant v: every kink of the lifter
///   outline (the upper end of the parallel sides, the fillet tangent points, the chamfer-top
///   corner, the top v = H) and the insert or cap boundaries are rows; between two of them the
///   rows are equally spaced, at most profile_element_size apart, and on a fillet also close
///   enough for the arc's chords to be at most profile_element_size. Node (i, j) sits at
///   u = s_i umax(v_j), umax(v) the lifter's half width at height v (sides, fillet arcs,
///   chamfers; the same geometry as the outline, from lifter_shape.h), s_i in [-1, 1]. Rows below
///   the lowest kink v_b are blended onto the plate circle, v = v_j + rise(u) (1 - v_j / v_b) with
///   rise(u) = R - sqrt(R^2 - u^2): row 0 lies exactly on the circle (so it is shared with the
///   plate) and the kink row is straight. Without an insert the s_i are equally spaced and
///   n_u = ceil(base / profile_element_size) rounded up to an even number (at least 2), so u = 0
///   is a column line and the lifter's tip and true base are mesh vertices. With an insert the
///   lines |u| = insert_width / 2 are column lines too (the insert is a block of whole cells):
///   ceil(insert_width / size) columns rounded up to even between them, ceil(((base - width) / 2)
///   / size) on either side. The top row is the flat top.
/// - Plates: the annulus between R and R + plate_thickness, n_t = ceil(t / thickness_element_size)
///   layers of nodes on radial lines. Around the circumference the plate surface nodes are the
///   lifters' base rows (shared, so the mesh is conforming) and, in each gap, equal angular steps
///   with chords at most profile_element_size and steps of at most 10 deg (as the outline, so a
///   coarse mesh keeps the plates round). A plain liner (no lifters) is the annulus alone.
/// - Materials: lifter cells LinerMaterial::lifter, plate cells plate, insert or cap cells steel.
///   cell_lifter is k for lifter k's cells and for the plate cells under lifter k or in the gap
///   after it (0 for every cell of a plain liner, as in ProfileOutline).
/// - Boundary faces, grouped by id in this order: the bolted face at r = R + t; the contact
///   surface (lifter sides, fillets, chamfers and tops, and the plate in the gaps), each face
///   tagged with its SurfacePart and lifter index as in make_outline; axial_front at z = z0;
///   axial_back at z = z1. The lifter bases on the plates are internal faces.
///
/// Fidelity: lifter sides, chamfers and tops are exact. Arcs (plates, bolted face, fillets) are
/// chords whose nodes lie exactly on the arc, so the meshed volume misses the circular segments
/// outside each chord of the bolted face and of the fillets and adds those inside the plate's
/// surface chords in the gaps: per chord of angle delta on radius r, r^2 (delta - sin delta) / 2
/// times the length. For the pilot mill at the default controls that is 1.2e-4 of the volume.
///
/// Quality: with sharp corners the smallest corner angle of the cross-section is where a row meets
/// a chamfer (45 deg for the pilot mill: scaled Jacobian 0.71). Rows of constant v meet a fillet
/// that turns toward the flat top at a shallow angle: one row on a 45-deg top fillet gives
/// 22.5 deg (scaled Jacobian 0.38), and the more rows a large radius needs, the flatter the cells
/// next to the top (0.27 at 0.02 m, 0.22 at 0.03 m with the default controls). The fillets' chords
/// cost the pilot mill 7.7e-4 of its volume at 0.01 m radius, 9.4e-4 at 0.02 m, 1.5e-3 at 0.03 m.
/// Keep the corner radius near the element size or below. make_liner_hex_mesh refuses fillets
/// that leave no straight part of the sides or less than a tenth of the top flat.

#include <array>
#include <stdexcept>
#include <string>
#include <utility>

#include "tumbler/meshes/hex_mesh.h"
#include "tumbler/meshes/liner_profile.h"

namespace tumbler::meshes {

/// Steel in the lifters: none, a rectangular insert inside each lifter, or a cap on top of it.
enum class LifterSteel { none, insert, cap };

/// Controls of the liner hex mesh. Lengths in metres.
struct HexMeshControls {
  /// Target edge length along the profile: around the plates, across and up the lifters [m].
  double profile_element_size = 0.015;
  /// Target edge length through the plate thickness [m].
  double thickness_element_size = 0.015;
  /// Target edge length along z [m].
  double axial_element_size = 0.0125;
  /// Axial extent [m]: a slice or the full length of the mill.
  double z0 = 0.0, z1 = 0.1;
  LifterSteel steel = LifterSteel::none;
  /// Insert, in the lifter frame: |u| <= insert_width / 2, insert_bottom <= v <= insert_top [m].
  /// It must lie in the parallel-sided part of the lifter, above the plate.
  double insert_width = 0.04, insert_bottom = 0.01, insert_top = 0.05;
  /// Cap: the top of the lifter, v >= H - cap_thickness [m].
  double cap_thickness = 0.01;
};

/// A mesh control (or a profile property the mesh cannot honour) outside its valid range.
/// parameter() is the case-file entry name: "Profile element size", "Thickness element size",
/// "Axial element size", "Length", "Steel", "Insert width", "Insert bottom", "Insert top",
/// "Cap thickness", or "Lifter corner radius" for fillets that leave no straight side or no flat
/// top to grid; what() says the value, the allowed range and why.
class MeshError : public std::invalid_argument {
 public:
  MeshError(std::string parameter, const std::string& message)
      : std::invalid_argument(message), parameter_(std::move(parameter)) {}
  const std::string& parameter() const noexcept { return parameter_; }

 private:
  std::string parameter_;
};

/// Throws MeshError for the first invalid control. Calls check_profile first (the allowed ranges
/// of the steel depend on the lifter's shape), so it may throw ProfileError. Also refuses element
/// sizes that would give more than 5e8 cells, as a likely unit mistake.
void check_controls(const LinerProfile& profile, const HexMeshControls& controls);

/// The liner's hex mesh (see the file comment for the scheme). Calls check_profile and
/// check_controls.
HexMesh make_liner_hex_mesh(const LinerProfile& profile, const HexMeshControls& controls);

/// The sensor points of lifter k in the shell frame at axial position z: [0] its tip (u = 0,
/// v = H, the centre of the top) and [1] its true base (u = 0, v = 0, on the plate surface under
/// the lifter's centre line), the two nodes whose relative displacement is the lifter's deflection
/// in docs/validation.md. Both are vertices of make_liner_hex_mesh's mesh when z is on a layer.
/// Throws std::out_of_range for k >= lifter_count; calls check_profile.
std::array<std::array<double, 3>, 2> lifter_tip_and_base(const LinerProfile& profile,
                                                         unsigned k,
                                                         double z);

}  // namespace tumbler::meshes
