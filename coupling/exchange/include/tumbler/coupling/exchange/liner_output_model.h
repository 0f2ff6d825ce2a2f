#pragma once
/// @file liner_output_model.h
/// The deal.II model of a coupled run's liner (structure::LinerModel), mirroring the explicit
/// liner that takes the steps: the same mesh, materials, axial constraint and added contact
/// mass, and on each sync the explicit liner's displacement, velocity, frame, surface forces and
/// stress maxima. It writes the liner's frames and serves static solves and reactions. Built only
/// where deal.II is (not in the lean configuration).

#include <cstdint>
#include <memory>

namespace tumbler::structure {
class LinerModel;
}

namespace tumbler::coupling::exchange {

class LinerCoupler;

class LinerOutputModel {
 public:
  /// The model of `coupler`'s liner, with the contact mass of its plan (call after
  /// LinerCoupler::apply) and its state as of now.
  explicit LinerOutputModel(const LinerCoupler& coupler);
  ~LinerOutputModel();
  LinerOutputModel(const LinerOutputModel&) = delete;
  LinerOutputModel& operator=(const LinerOutputModel&) = delete;

  /// Takes the explicit liner's current state, frame and surface forces (nothing when it has
  /// them already) and the measures' stress maxima.
  void sync();

  structure::LinerModel& model() { return *model_; }
  const structure::LinerModel& model() const { return *model_; }

 private:
  const LinerCoupler& coupler_;
  std::unique_ptr<structure::LinerModel> model_;
  std::uint64_t synced_revision_ = 0;  ///< the explicit liner's state revision at the last sync
  bool synced_ = false;
};

}  // namespace tumbler::coupling::exchange
