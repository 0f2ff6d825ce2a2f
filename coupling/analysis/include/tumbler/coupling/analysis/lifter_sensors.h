#pragma once
/// @file lifter_sensors.h
/// What an instrumented liner records in a coupled run: per sensor lifter its deflection (tip
/// minus true base, tangential), the contact force on its faces, the section force behind it and
/// a strain gauge in its rubber, each as a time series and binned against the lifter angle; the
/// stress probes; the largest von Mises stress over time and per revolution at full speed.
///
/// Angles follow the sensor convention (meshes/angle_convention.h): 0 at 9 o'clock, growing
/// with the rotation, so a lifter passes the bottom at 90.

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "tumbler/coupling/analysis/angle_binned_signal.h"
#include "tumbler/coupling/analysis/signature_features.h"
#include "tumbler/coupling/case/case_parameters.h"
#include "tumbler/meshes/hex_mesh.h"
#include "tumbler/structure/liner_measures.h"

namespace tumbler::coupling::analysis {

using Point3 = std::array<double, 3>;

/// A lifter's own frame (shell frame): e_r outward along its centre line, e_t along the rotation.
struct LifterFrame {
  Point3 er, et;
  double sensor_angle_deg;  ///< at shell angle 0, sensor convention, not wrapped
};

LifterFrame lifter_frame(const meshes::LinerProfile& profile, unsigned lifter);

/// The point (u, v) of a lifter's frame (u along e_t, v up from the plate surface) at axial z.
Point3 lifter_point(const meshes::LinerProfile& profile,
                    const LifterFrame& frame,
                    std::array<double, 2> uv,
                    double z);

/// The faces of a lifter that its contact force is split over: the leading face (side and
/// chamfer, towards the rotation), the top, the trailing face.
enum class LifterFace : int { leading = 0, top, trailing };
inline constexpr int kLifterFaces = 3;
/// Series names of the faces' forces: contact_force_leading, _top, _trailing.
const char* lifter_face_name(LifterFace face);

/// Each of lifter k's contact-surface `vertices`' share of each face: a vertex on an edge
/// between two faces splits its impulse equally between them, so the faces' forces add up to
/// the lifter's; a base fillet goes with the side it is on. Empty when the mesh names no parts
/// (a .msh).
std::vector<std::array<double, kLifterFaces>> lifter_face_shares(
    const meshes::HexMesh& mesh,
    const structure::ContactSurface& surface,
    unsigned k,
    const LifterFrame& frame,
    const std::vector<std::uint32_t>& vertices);

/// What one sensor lifter records.
struct LifterRecord {
  unsigned lifter = 0;
  LifterFrame frame{};
  unsigned sensor = 0, gauge = 0;       ///< the model's lifter sensor and strain-gauge probe
  std::vector<std::uint32_t> vertices;  ///< contact-surface vertices of the lifter's faces
  /// Per vertex its share of each face (lifter_face_shares); empty: no split (a .msh).
  std::vector<std::array<double, kLifterFaces>> face_share;
  Point3 impulse{0, 0, 0};                          ///< on the lifter since the last sample [N s]
  std::array<Point3, kLifterFaces> face_impulse{};  ///< on each face since the last sample
  double impulse_time = 0;
  std::vector<double> time, angle, revolution, deflection, force, force_t, force_r, section_t,
      section_r, strain;
  std::array<std::vector<double>, kLifterFaces> face_force;  ///< magnitude on each face [N]
  AngleBinnedSignal deflection_bins, force_bins, section_bins, strain_bins;
};

/// A stress probe at a point of the first sensor lifter.
struct StressProbe {
  Point3 point{};
  unsigned probe = 0;
  std::vector<double> von_mises, pressure, strain;
};

/// A lifter's signature over its steady passages: the -deflection's per-angle statistics and
/// its features.
struct LifterSignature {
  int first_revolution =
      0;  ///< of AngleBinnedSignal's count (passages of the lifter through 0 deg)
  AngleProfile deflection;
  SignatureFeatures features;  ///< of -deflection's per-angle mean (loaded is positive)
};

/// Features of the first sensor lifter's signature (for summaries and tests).
struct SignatureSummary {
  bool found = false;
  double toe_deg = 0, shoulder_deg = 0, largest_peak_deg = 0, peak_spacing_deg = 0;
  double peak_contact_force =
      0;                       ///< largest per-angle mean of the lifter's contact force (slice) [N]
  double peak_deflection = 0;  ///< largest per-angle mean of -deflection [m]
};

class LinerSensors {
 public:
  /// Registers the sensors of the case's Sensors subsection on the measures of a liner model
  /// built on `mesh` (in a coupled run the explicit liner's). Throws CaseError naming the parameter
  /// for a sensor point outside the rubber.
  LinerSensors(const cases::Case& c,
               const meshes::HexMesh& mesh,
               structure::LinerMeasures& measures);

  /// Adds the vertex impulses of the exchanges since the last sample (contact-surface vertex i's
  /// at 3 i .. 3 i + 2, shell frame [N s]) over the `duration` [s] they cover to each lifter's
  /// contact force.
  void record_impulse(const std::vector<double>& impulse, double duration);
  /// From now on the run is at full speed (shell angle `shell_angle` [rad]): signatures are
  /// binned and the stress maxima start afresh.
  void start_steady_state(double shell_angle);
  /// Records every sensor and probe at the current state.
  void sample(double time, double shell_angle);
  /// The structure's step dt [s] and the contact spring [N/m] and dashpot [N s/m] per surface
  /// vertex: with them, each sample that compresses the rubber more than any before (det F below
  /// kStepCheckVolumeRatio and kStepCheckSpacing below the last one checked) also takes the
  /// critical step at that state (LinerMeasures::step_margin), where the stiffened rubber is nearest
  /// to making the explicit step unstable.
  void check_step_at_compression(double dt, double contact_stiffness, double contact_damping);
  static constexpr double kStepCheckVolumeRatio = 0.9, kStepCheckSpacing = 0.02;
  /// dt over the critical step at the most compressed state checked (0 when none was), that
  /// state's smallest det F (within kStepCheckSpacing of the least) and its margin.
  double least_volume_ratio_step_ratio() const { return least_volume_ratio_step_ratio_; }
  double checked_volume_ratio() const { return last_checked_volume_ratio_; }
  const structure::StepMargin& least_volume_ratio_step_margin() const { return step_margin_; }

  const std::vector<LifterRecord>& lifters() const { return lifters_; }
  const std::vector<StressProbe>& probes() const { return probes_; }
  /// The shell's angle since the run's start at each sample [deg, not wrapped]: with a lifter's
  /// sensor_angle_deg, its angle at every sample; the trigger of a synthetic record.
  const std::vector<double>& shell_angle_deg() const { return shell_angle_deg_; }
  const std::vector<double>& stress_time() const { return stress_time_; }
  const std::vector<double>& max_von_mises() const { return max_von_mises_; }
  const std::vector<double>& revolution_max_von_mises() const { return revolution_max_von_mises_; }
  /// The smallest Gauss-point det F over the liner at each sample (how near a cell is to
  /// inverting), and the sample where it was smallest (its time and cell).
  const std::vector<double>& smallest_volume_ratio() const { return smallest_volume_ratio_; }
  const structure::StressSummary& least_volume_ratio() const { return least_volume_ratio_; }
  double least_volume_ratio_time() const { return least_volume_ratio_time_; }
  const structure::LinerMeasures& measures() const { return measures_; }

  /// The signature of one lifter's record from its second full passage at full speed on (or the
  /// first, or any there is).
  LifterSignature signature(const LifterRecord& record) const;
  SignatureSummary signature_summary() const;

  /// Shows a checkpoint's archive every member of the state (state_archive.h), for writing and
  /// reading alike.
  template <class Archive>
  void archive(Archive& a) {
    for (LifterRecord& r : lifters_)
      a.group("lifter_" + std::to_string(r.lifter), [&] {
        a.plain("impulse", r.impulse);
        a.number("impulse_time", r.impulse_time);
        for (auto [name, v] : {std::pair{"time", &r.time},
                               {"angle", &r.angle},
                               {"revolution", &r.revolution},
                               {"deflection", &r.deflection},
                               {"force", &r.force},
                               {"force_t", &r.force_t},
                               {"force_r", &r.force_r},
                               {"section_t", &r.section_t},
                               {"section_r", &r.section_r},
                               {"strain", &r.strain},
                               {"force_leading", &r.face_force[0]},
                               {"force_top", &r.face_force[1]},
                               {"force_trailing", &r.face_force[2]}})
          a.numbers(name, *v);
        a.plain("face_impulse", r.face_impulse);
        for (auto [name, bins] : {std::pair{"deflection_bins", &r.deflection_bins},
                                  {"force_bins", &r.force_bins},
                                  {"section_bins", &r.section_bins},
                                  {"strain_bins", &r.strain_bins}})
          a.group(name, [&] { bins->archive(a); });
      });
    for (std::size_t k = 0; k < probes_.size(); ++k)
      a.group("probe_" + std::to_string(k), [&] {
        a.numbers("von_mises", probes_[k].von_mises);
        a.numbers("pressure", probes_[k].pressure);
        a.numbers("strain", probes_[k].strain);
      });
    for (auto [name, v] : {std::pair{"shell_angle_deg", &shell_angle_deg_},
                           {"stress_time", &stress_time_},
                           {"max_von_mises", &max_von_mises_},
                           {"revolution_max_von_mises", &revolution_max_von_mises_},
                           {"smallest_volume_ratio", &smallest_volume_ratio_}})
      a.numbers(name, *v);
    std::vector<structure::StressSummary> least{least_volume_ratio_};
    a.plain("least_volume_ratio", least);
    std::vector<structure::StepMargin> margin{step_margin_};
    a.plain("step_margin", margin);
    if constexpr (Archive::reading) {
      if (least.size() != 1 || margin.size() != 1)
        throw std::runtime_error("checkpoint: the sensors' least volume ratio or step margin");
      least_volume_ratio_ = least[0];
      step_margin_ = margin[0];
    }
    a.number("least_volume_ratio_time", least_volume_ratio_time_);
    a.number("last_checked_volume_ratio", last_checked_volume_ratio_);
    a.number("least_volume_ratio_step_ratio", least_volume_ratio_step_ratio_);
    a.number("steady_angle", steady_angle_);
    a.integer("revolution_of_max", revolution_of_max_);
  }

 private:
  int first_steady_revolution(const LifterRecord& r) const;

  structure::LinerMeasures& measures_;
  std::vector<LifterRecord> lifters_;
  std::vector<StressProbe> probes_;
  std::vector<double> shell_angle_deg_;
  std::vector<double> stress_time_, max_von_mises_, revolution_max_von_mises_;
  std::vector<double> smallest_volume_ratio_;
  structure::StressSummary least_volume_ratio_;
  double least_volume_ratio_time_ = 0;
  double check_dt_ = 0, check_k_ = 0, check_c_ = 0, last_checked_volume_ratio_ = 1;
  double least_volume_ratio_step_ratio_ = 0;
  structure::StepMargin step_margin_;
  double steady_angle_ = -1;  ///< shell angle at full speed [rad]; < 0 before
  int revolution_of_max_ = -1;
};

}  // namespace tumbler::coupling::analysis
