// The shell's accelerometers, hoop strain gauges and bolt loads (shell_sensors.h).

#include "tumbler/coupling/analysis/shell_sensors.h"

#include <cmath>

#include "tumbler/coupling/case/case_error.h"
#include "tumbler/meshes/angle_convention.h"

namespace tumbler::coupling::analysis {

namespace {
constexpr double kPi = 3.14159265358979323846;

/// a - b wrapped to (-pi, pi].
double angle_between(double a, double b) {
  return std::remainder(a - b, 2.0 * kPi);
}
}  // namespace

ShellSensors::ShellSensors(const cases::Case& c, const structure::ExplicitLiner& liner)
    : liner_(liner) {
  const structure::RingShell* ring = liner.shell();
  if (!ring)
    throw std::logic_error("ShellSensors: the liner has no ring shell");
  outer_radius_ = ring->midline_radius() + 0.5 * c.structure.options.shell.thickness;
  const structure::ExplicitLinerSetup& s = liner.setup();
  const double half_patch = 0.5 * c.structure.bolt_spacing_deg * kPi / 180.0;
  for (std::size_t k = 0; k < c.structure.shell_sensor_angles_deg.size(); ++k) {
    ShellSensorRecord r;
    r.index = unsigned(k);
    r.sensor_angle_deg = c.structure.shell_sensor_angles_deg[k];
    r.math_angle = meshes::math_angle_from_sensor_deg(r.sensor_angle_deg) * kPi / 180.0;
    for (std::size_t j = 0; j < s.driven_node.size(); ++j) {
      const structure::Vector3& x = s.reference_position[s.driven_node[j]];
      const double a = std::atan2(x[1], x[0]);
      if (std::abs(angle_between(a, r.math_angle)) <= half_patch) {
        r.bolt_nodes.push_back(std::uint32_t(j));
        r.bolt_cos.push_back(std::cos(a));
        r.bolt_sin.push_back(std::sin(a));
      }
    }
    if (r.bolt_nodes.empty())
      throw cases::CaseError("Shell/Bolt spacing",
                             "the bolt at sensor position " + std::to_string(r.sensor_angle_deg) +
                                 " deg holds no node of the bolted face within +-half of " +
                                 std::to_string(c.structure.bolt_spacing_deg) +
                                 " deg; make it wider than the mesh's spacing");
    sensors_.push_back(std::move(r));
  }
}

void ShellSensors::sample(double time, double shell_angle) {
  const structure::RingShell& ring = *liner_.shell();
  const structure::FrameState& f = liner_.frame();
  const double c = std::cos(f.angle), sn = std::sin(f.angle);
  const structure::Vector3& g = f.gravity;
  const double gs[2] = {c * g[0] + sn * g[1], -sn * g[0] + c * g[1]};  // R(-theta) g
  const double zeta = outer_radius_ - ring.midline_radius();
  const std::vector<double>& force = liner_.shell_interface_forces();
  const double shell_deg = shell_angle * 180.0 / kPi;
  for (ShellSensorRecord& r : sensors_) {
    const structure::RingPoint p = ring.point(r.math_angle, zeta);
    const double er[2] = {std::cos(r.math_angle), std::sin(r.math_angle)};
    const double et[2] = {-er[1], er[0]};
    const double g_r = gs[0] * er[0] + gs[1] * er[1], g_t = gs[0] * et[0] + gs[1] * et[1];
    const double radius = outer_radius_ + p.u_r;
    r.acceleration_radial.push_back(p.a_r - 2.0 * f.omega * p.v_t - f.omega * f.omega * radius -
                                    g_r);
    r.acceleration_tangential.push_back(p.a_t + 2.0 * f.omega * p.v_r + f.omega_dot * radius - g_t);
    r.hoop_strain.push_back(p.hoop_strain);
    double pull = 0.0;
    if (!force.empty())
      for (std::size_t i = 0; i < r.bolt_nodes.size(); ++i) {
        const std::uint32_t j = r.bolt_nodes[i];
        pull -= force[2 * j] * r.bolt_cos[i] + force[2 * j + 1] * r.bolt_sin[i];
      }
    r.bolt_load.push_back(pull);
    r.time.push_back(time);
    r.shell_angle_deg.push_back(shell_deg);
    r.angle_deg.push_back(meshes::wrap_degrees(r.sensor_angle_deg + shell_deg));
    r.revolution.push_back(steady_angle_ >= 0 ? (shell_angle - steady_angle_) / (2 * kPi) : 0.0);
  }
}

}  // namespace tumbler::coupling::analysis
