#pragma once
/// @file surface_link.h
/// The exchange's work on each contact-surface vertex, done where the liner's arrays live: on the
/// CPU in host memory, on a CUDA device in device memory, so that a run with both the charge and
/// the liner on the device never copies the surface through the host.
///
/// Each exchange (liner_coupler.h):
///  - surface_to_walls: surface vertex i's X + u^n and v^{n-1/2} become charge wall vertex i;
///  - impulses_to_surface: the charge's impulse J_i over the exchange plus the pulp's share P_i
///    become the surface force (J_i + P_i) / dt_s; J_i is zeroed where it lay (the charge's own
///    array), kept as the last exchange's, and J_i + P_i is added to the sensors' running sum.
/// When the charge runs on another backend than the liner, its arrays come and go through the
/// host (LinerCoupler stages them) and the same kernels run on the liner's side.

#include <memory>
#include <vector>

#include "tumbler/charge/vec3.h"
#include "tumbler/execution/backend.h"
#include "tumbler/structure/explicit/explicit_liner.h"

namespace tumbler::coupling::exchange {

class SurfaceLink {
 public:
  using Surface = structure::ExplicitLiner::SurfaceArrays;
  virtual ~SurfaceLink() = default;

  /// Writes the first surface.count wall vertices, in the liner's memory.
  virtual void surface_to_walls(const Surface& surface,
                                charge::Vec3* position,
                                charge::Vec3* velocity) = 0;
  /// The surface forces from the impulses in `impulse` (the liner's memory; null: none), which
  /// are zeroed, and the pulp's share when with_pulp, over an exchange of `duration` [s].
  virtual void impulses_to_surface(charge::Vec3* impulse,
                                   bool with_pulp,
                                   double duration,
                                   const Surface& surface) = 0;
  /// As impulses_to_surface, the impulses given on the host (a charge on another backend).
  virtual void host_impulses_to_surface(const std::vector<charge::Vec3>& impulse,
                                        bool with_pulp,
                                        double duration,
                                        const Surface& surface) = 0;
  /// The pulp's share of each exchange, one per surface vertex [N s].
  virtual void set_pulp_share(const std::vector<charge::Vec3>& share) = 0;
  /// The charge's impulse on each surface vertex in the last exchange [N s], copied to the host.
  virtual std::vector<charge::Vec3> last_charge_impulse() const = 0;
  /// The charge's and the pulp's impulse on each surface vertex since the last take, 3 per vertex
  /// [N s], copied to the host; zeroes the sum.
  virtual std::vector<double> take_sensor_impulse() = 0;
  /// The sensors' sum as it stands, and setting it and the last exchange's impulses (a
  /// checkpoint's); set_state throws std::invalid_argument for arrays of another surface.
  virtual std::vector<double> sensor_impulse() const = 0;
  virtual void set_state(const std::vector<double>& sensor_impulse,
                         const std::vector<charge::Vec3>& last_charge_impulse) = 0;
};

/// The link on `backend` for `vertex_count` surface vertices; throws std::invalid_argument for
/// CUDA in a build without it.
std::unique_ptr<SurfaceLink> make_surface_link(execution::Backend backend, int vertex_count);

}  // namespace tumbler::coupling::exchange
