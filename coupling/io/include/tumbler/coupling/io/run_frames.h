#pragma once
/// @file run_frames.h
/// A run's ParaView frames: the particles (.vtp), the slurry's particles (.vtp), the liner (the rigid wall's turned surface as
/// .vtp, or the deformable liner's volume .pvtu and deformed contact surface .vtp with its wear
/// so far), and the .pvd collections that tie them to the simulated time.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tumbler/charge/charge_solver.h"
#include "tumbler/charge/sph_fluid.h"
#include "tumbler/coupling/analysis/wear_totals.h"
#include "tumbler/meshes/surface_mesh.h"

namespace tumbler::coupling::exchange {
class LinerCoupler;
}

namespace tumbler::coupling::io {

/// A run's frames, written as the run goes.
class RunFrames {
 public:
  virtual ~RunFrames() = default;

  /// The particles at `time`.
  virtual void write_particles(double time, const charge::ParticleSnapshot& particles) = 0;
  /// The slurry's SPH particles at `time`: velocity, pressure and density (the superficial eps
  /// rho_f), with a radius of half the particle spacing [m] for ParaView's point scale.
  virtual void write_slurry(double time, const charge::SphSnapshot& slurry, double spacing) = 0;
  /// The rigid liner's wall (shell frame) turned by the shell angle [rad].
  virtual void write_rigid_liner(double time,
                                 const meshes::SurfaceMesh& walls,
                                 double shell_angle) = 0;
  /// The deformable liner of `coupler`: its volume (the deal.II model mirroring the explicit
  /// liner, built at the first frame) and its deformed contact surface `wall` (reference
  /// configuration) with the displacement and the wear so far on each triangle.
  virtual void write_deformable_liner(double time,
                                      const exchange::LinerCoupler& coupler,
                                      const meshes::SurfaceMesh& wall,
                                      const analysis::WearTotals& wear) = 0;
  /// The .pvd collections of the frames written (none when there were none).
  virtual void write_collections() const = 0;

  /// The frames written so far, each collection's (time, file) in order: what a checkpoint holds,
  /// so that a resumed run numbers its frames on and its collections list them all.
  struct Written {
    std::vector<std::pair<double, std::string>> particles, liner, surface, slurry;
  };
  virtual Written written() const = 0;
  virtual void set_written(const Written& frames) = 0;
};

/// Whether this build writes ParaView frames: where VTK and deal.II are; the lean build writes
/// none (a case that asks for them is refused before its run).
bool frames_available();

/// The frames of a run into `directory`; null where frames_available() is false.
std::unique_ptr<RunFrames> open_frames(const std::string& directory);

}  // namespace tumbler::coupling::io
