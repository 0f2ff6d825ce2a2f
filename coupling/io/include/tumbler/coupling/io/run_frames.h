#pragma once
/// @file run_frames.h
/// A run's ParaView frames: the particles (.vtp), the liner (the rigid wall's turned surface as
/// .vtp, or the deformable liner's volume .pvtu and deformed contact surface .vtp with its wear
/// so far), and the .pvd collections that tie them to the simulated time.

#include <string>
#include <utility>
#include <vector>

#include "tumbler/charge/charge_solver.h"
#include "tumbler/coupling/analysis/wear_totals.h"
#include "tumbler/meshes/surface_mesh.h"

namespace tumbler::structure {
class LinerModel;
}

namespace tumbler::coupling::io {

class RunFrames {
 public:
  explicit RunFrames(std::string directory) : directory_(std::move(directory)) {}

  /// The particles at `time`.
  void write_particles(double time, const charge::ParticleSnapshot& particles);
  /// The rigid liner's wall (shell frame) turned by the shell angle [rad].
  void write_rigid_liner(double time, const meshes::SurfaceMesh& walls, double shell_angle);
  /// The deformable liner: its volume and its deformed contact surface `wall` (reference
  /// configuration) with the displacement and the wear so far on each triangle.
  void write_deformable_liner(double time,
                              const structure::LinerModel& model,
                              const meshes::SurfaceMesh& wall,
                              const analysis::WearTotals& wear);
  /// The .pvd collections of the frames written (none when there were none).
  void write_collections() const;

 private:
  std::string directory_;
  std::vector<std::pair<double, std::string>> particle_frames_, liner_frames_, surface_frames_;
};

}  // namespace tumbler::coupling::io
