#pragma once
/// @file shell_sensors.h
/// The steel shell's sensors of a coupled run (Shell/Sensor positions): at each position on the
/// shell's outer surface an accelerometer with radial and tangential axes, a hoop strain gauge and
/// the load of the liner bolt there, recorded at the lifter sensors' samples.
///
/// The accelerometer turns with the shell and reads, as an accelerometer does, the specific force
/// a - g along its axes: radial (outward) a_r - 2 omega v_t - omega^2 r - g_r, tangential (along the
/// rotation) a_t + 2 omega v_r + omega_dot r - g_t, with (u, v, a) the ring's motion relative to
/// the shell frame at the point, r its radius and g_r, g_t gravity along the axes: at rest it reads
/// +g at the top (radial axis up); turning, gravity goes round once a revolution, the centripetal
/// part is steady, and the vibration rides on both. Its axial axis reads nothing in a slice (the
/// ring has no axial motion). The bolt's load is the liner's pull on the shell (inward positive:
/// the bolt's tension above its preload, which is not modelled) over +-half the bolt spacing round
/// the shell and the slice's length. The sensors have their own sample rate (Shell/Sample rate):
/// the ring's lowest modes are at some hundred Hz, above the lifter sensors' usual rate.

#include <cstdint>
#include <string>
#include <vector>

#include "tumbler/coupling/case/case_parameters.h"
#include "tumbler/structure/explicit/explicit_liner.h"

namespace tumbler::coupling::analysis {

struct ShellSensorRecord {
  unsigned index = 0;
  double sensor_angle_deg = 0;             ///< at shell angle 0, sensor convention
  double math_angle = 0;                   ///< polar angle in the shell frame [rad]
  std::vector<std::uint32_t> bolt_nodes;   ///< indices among the liner's driven nodes
  std::vector<double> bolt_cos, bolt_sin;  ///< their outward radial directions
  /// The sensor's angle (wrapped) and the revolutions since full speed (0 before), as a lifter's.
  std::vector<double> time, angle_deg, revolution;
  std::vector<double> shell_angle_deg;  ///< the shell's angle since the start (not wrapped) [deg]
  std::vector<double> acceleration_radial, acceleration_tangential;  ///< [m/s^2]
  std::vector<double> hoop_strain;                                   ///< outer surface [1]
  std::vector<double> bolt_load;                                     ///< [N]
};

class ShellSensors {
 public:
  /// The case's Shell/Sensor positions on the liner's ring. Throws CaseError naming
  /// "Shell/Bolt spacing" when a bolt's patch holds no node of the bolted face.
  ShellSensors(const cases::Case& c, const structure::ExplicitLiner& liner);

  /// From now on the run is at full speed: the revolutions count from shell angle `shell_angle`.
  void start_steady_state(double shell_angle) { steady_angle_ = shell_angle; }
  /// Records every sensor at the liner's current state (shell angle since the start [rad]).
  void sample(double time, double shell_angle);
  const std::vector<ShellSensorRecord>& sensors() const { return sensors_; }
  double outer_radius() const { return outer_radius_; }

  /// Shows a checkpoint's archive every member of the state (state_archive.h), for writing and
  /// reading alike.
  template <class Archive>
  void archive(Archive& a) {
    a.number("steady_angle", steady_angle_);
    for (ShellSensorRecord& r : sensors_)
      a.group("sensor_" + std::to_string(r.index), [&] {
        for (auto [name, v] : {std::pair{"time", &r.time},
                               {"angle_deg", &r.angle_deg},
                               {"revolution", &r.revolution},
                               {"shell_angle_deg", &r.shell_angle_deg},
                               {"acceleration_radial", &r.acceleration_radial},
                               {"acceleration_tangential", &r.acceleration_tangential},
                               {"hoop_strain", &r.hoop_strain},
                               {"bolt_load", &r.bolt_load}})
          a.numbers(name, *v);
      });
  }

 private:
  const structure::ExplicitLiner& liner_;
  std::vector<ShellSensorRecord> sensors_;
  double outer_radius_ = 0;
  double steady_angle_ = -1;  ///< shell angle at full speed's start, or < 0 before it [rad]
};

}  // namespace tumbler::coupling::analysis
