#pragma once
/// @file surface_link_core.h
/// SurfaceLink over an execution policy: the per-vertex laws once, for the host and the device.

#include <stdexcept>
#include <string>
#include <vector>

#include "tumbler/coupling/exchange/surface_link.h"
#include "tumbler/execution/host_device.h"

namespace tumbler::coupling::exchange {
namespace link_detail {

using charge::real;
using charge::Vec3;
using Surface = SurfaceLink::Surface;

/// Surface vertex i as charge wall vertex i: X + u, and v relative to the shell.
TUMBLER_HD_INLINE void surface_vertex_to_wall(const Surface& s, int i, Vec3* x, Vec3* v) {
  const int n = 3 * s.node[i];
  x[i] = Vec3{real(s.reference_position[n] + s.displacement[n]),
              real(s.reference_position[n + 1] + s.displacement[n + 1]),
              real(s.reference_position[n + 2] + s.displacement[n + 2])};
  v[i] = Vec3{real(s.velocity[n]), real(s.velocity[n + 1]), real(s.velocity[n + 2])};
}

/// Vertex i's load over the exchange: the charge's impulse (taken: zeroed where it lay) and the
/// pulp's share as the force J / dt on the surface; the charge's part kept, the whole summed for
/// the sensors (3 doubles per vertex).
TUMBLER_HD_INLINE void vertex_load(Vec3* impulse,
                                   const Vec3* pulp,
                                   double duration,
                                   int i,
                                   Vec3* last_charge,
                                   double* sensor,
                                   double* force) {
  const Vec3 j = impulse ? impulse[i] : Vec3{0, 0, 0};
  last_charge[i] = j;
  Vec3 total = j;
  if (pulp)
    total += pulp[i];
  const double each[3] = {double(total.x), double(total.y), double(total.z)};
  for (int d = 0; d < 3; ++d) {
    force[3 * i + d] = each[d] / duration;
    sensor[3 * i + d] += each[d];
  }
  if (impulse)
    impulse[i] = Vec3{0, 0, 0};
}

}  // namespace link_detail

template <class Exec>
class SurfaceLinkCore final : public SurfaceLink {
 public:
  template <class T>
  using Buffer = typename Exec::template Buffer<T>;

  explicit SurfaceLinkCore(int vertex_count) : count_(vertex_count) {
    const std::vector<charge::Vec3> zero(std::size_t(count_), charge::Vec3{0, 0, 0});
    pulp_.upload(zero);
    last_charge_.upload(zero);
    staged_.upload(zero);
    sensor_.upload(std::vector<double>(3 * std::size_t(count_), 0.0));
  }

  void surface_to_walls(const Surface& surface,
                        charge::Vec3* position,
                        charge::Vec3* velocity) override {
    check(surface);
    Exec::for_each(count_, [=] TUMBLER_LAMBDA(int i) {
      link_detail::surface_vertex_to_wall(surface, i, position, velocity);
    });
  }

  void impulses_to_surface(charge::Vec3* impulse,
                           bool with_pulp,
                           double duration,
                           const Surface& surface) override {
    check(surface);
    const charge::Vec3* pulp = with_pulp ? pulp_.data() : nullptr;
    charge::Vec3* last = last_charge_.data();
    double* sensor = sensor_.data();
    double* force = surface.force;
    Exec::for_each(count_, [=] TUMBLER_LAMBDA(int i) {
      link_detail::vertex_load(impulse, pulp, duration, i, last, sensor, force);
    });
  }

  void host_impulses_to_surface(const std::vector<charge::Vec3>& impulse,
                                bool with_pulp,
                                double duration,
                                const Surface& surface) override {
    if (impulse.size() < std::size_t(count_))
      throw std::invalid_argument("SurfaceLink: " + std::to_string(impulse.size()) +
                                  " impulses for " + std::to_string(count_) + " vertices");
    staged_.upload(std::vector<charge::Vec3>(impulse.begin(), impulse.begin() + count_));
    impulses_to_surface(staged_.data(), with_pulp, duration, surface);
  }

  void set_pulp_share(const std::vector<charge::Vec3>& share) override {
    if (share.size() != std::size_t(count_))
      throw std::invalid_argument("SurfaceLink: " + std::to_string(share.size()) +
                                  " pulp impulses for " + std::to_string(count_) + " vertices");
    pulp_.upload(share);
  }

  std::vector<charge::Vec3> last_charge_impulse() const override {
    std::vector<charge::Vec3> out;
    last_charge_.download(out);
    return out;
  }

  std::vector<double> sensor_impulse() const override {
    std::vector<double> out;
    sensor_.download(out);
    return out;
  }

  void set_state(const std::vector<double>& sensor_impulse,
                 const std::vector<charge::Vec3>& last_charge_impulse) override {
    if (sensor_impulse.size() != 3 * std::size_t(count_) ||
        last_charge_impulse.size() != std::size_t(count_))
      throw std::invalid_argument("SurfaceLink: a state of " +
                                  std::to_string(last_charge_impulse.size()) +
                                  " vertices for a link of " + std::to_string(count_));
    sensor_.upload(sensor_impulse);
    last_charge_.upload(last_charge_impulse);
  }

  std::vector<double> take_sensor_impulse() override {
    std::vector<double> out;
    sensor_.download(out);
    double* sensor = sensor_.data();
    Exec::for_each(3 * count_, [=] TUMBLER_LAMBDA(int k) { sensor[k] = 0.0; });
    return out;
  }

 private:
  void check(const Surface& surface) const {
    if (surface.count != count_)
      throw std::invalid_argument("SurfaceLink: a surface of " + std::to_string(surface.count) +
                                  " vertices for a link of " + std::to_string(count_));
  }

  int count_ = 0;
  Buffer<charge::Vec3> pulp_, last_charge_, staged_;
  Buffer<double> sensor_;
};

}  // namespace tumbler::coupling::exchange
