#pragma once
/// @file explicit_liner_measures.h
/// The measures of the explicit liner (liner_measures.h) without deal.II: a coupled run's lifter
/// sensors, strain gauges, stress summary and maxima and step margin read the explicit liner's own
/// state, so the run needs no deal.II model to measure. The state is copied to the host once per
/// state (a step, or a set displacement): a sample of many sensors copies u once, and only when it
/// is read; the stress summary's cells are evaluated in the liner's backend, and only their
/// values come back. The cell laws are the kernel's (hex_cell_kernel.h), as in the steps and in LinerModel,
/// which these readings are tested against.

#include <cstdint>
#include <vector>

#include "tumbler/structure/explicit/explicit_liner.h"
#include "tumbler/structure/liner_measures.h"

namespace tumbler::structure {

struct ExplicitLinerSetup;

class ExplicitLinerMeasures final : public LinerMeasures {
 public:
  /// Measures `liner`, which must outlive this.
  explicit ExplicitLinerMeasures(const ExplicitLiner& liner);

  const ContactSurface& contact_surface() const override;
  unsigned add_lifter_sensor(const LifterSensorDefinition& definition) override;
  LifterSensorReading read_lifter_sensor(unsigned sensor) const override;
  unsigned add_point_probe(const PointProbeDefinition& definition) override;
  PointProbeReading read_point_probe(unsigned probe) const override;
  StressSummary stress_summary() const override;
  void update_stress_maxima() override;
  void reset_stress_maxima() override;
  StressSummary stress_maxima() const override;
  StepMargin step_margin(double contact_stiffness_per_vertex = 0.0,
                         double contact_damping_per_vertex = 0.0,
                         double strain_floor = 1e-3) const override;

  /// The tracked per-cell maxima since the last reset, in mesh cell order [Pa].
  const std::vector<double>& cell_max_von_mises() const { return cell_max_von_mises_; }
  const std::vector<double>& cell_max_abs_pressure() const { return cell_max_abs_pressure_; }
  /// Sets both maxima (a checkpoint's), one value per cell; throws std::invalid_argument else.
  void set_stress_maxima(const std::vector<double>& von_mises,
                         const std::vector<double>& abs_pressure);

 private:
  struct Sensor {
    LifterSensorDefinition definition;
    LifterSensorNodes nodes;
  };
  struct Probe {
    Vector3 direction{};
    std::uint32_t cell = 0;
    double shape[8] = {};
    double gradients[24] = {};
  };

  /// u at the liner's current state, 3 per node (copied when the state has moved on).
  const std::vector<double>& u() const;
  /// The cell's nodal displacements (24).
  void gather(std::size_t cell, double* ue) const;
  /// Every cell's stress at the current state, in cell order (computed once per state, in the
  /// liner's backend); throws InvertedElementError naming the first inverted cell.
  const std::vector<ExplicitLiner::CellStressValues>& cell_stresses() const;

  const ExplicitLiner& liner_;
  const ExplicitLinerSetup& setup_;
  std::vector<Sensor> sensors_;
  std::vector<Probe> probes_;
  std::vector<double> cell_max_von_mises_, cell_max_abs_pressure_;
  mutable std::vector<double> u_;
  mutable std::uint64_t u_revision_ = ~std::uint64_t(0);
  mutable std::vector<ExplicitLiner::CellStressValues> stresses_;
  mutable std::uint64_t stresses_revision_ = ~std::uint64_t(0);
};

}  // namespace tumbler::structure
