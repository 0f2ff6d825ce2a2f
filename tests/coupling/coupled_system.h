#pragma once
// The charge system of a case against the coupler's surface, as run_mill builds it.

#include <memory>

#include "tumbler/coupling/case/case_parameters.h"
#include "tumbler/coupling/case/mill_case.h"
#include "tumbler/coupling/exchange/liner_coupler.h"

namespace tumbler::coupling::test {

struct CoupledSystem {
  std::unique_ptr<exchange::LinerCoupler> coupler;
  cases::MillModel model;
};

inline CoupledSystem coupled_system(const cases::Case& c) {
  CoupledSystem s;
  s.coupler = std::make_unique<exchange::LinerCoupler>(c);
  const meshes::SurfaceMesh wall = s.coupler->charge_wall();
  s.model = cases::build_mill_model(c.mill, &wall);
  s.model.setup.record_vertex_impulse = true;
  s.coupler->apply(s.coupler->plan_exchange(s.model), s.model);
  return s;
}

}  // namespace tumbler::coupling::test
