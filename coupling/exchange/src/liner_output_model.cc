#include "tumbler/coupling/exchange/liner_output_model.h"

#include <mpi.h>

#include "tumbler/coupling/exchange/liner_coupler.h"
#include "tumbler/structure/explicit/explicit_liner.h"
#include "tumbler/structure/explicit/explicit_liner_measures.h"
#include "tumbler/structure/liner_model.h"

namespace tumbler::coupling::exchange {

LinerOutputModel::LinerOutputModel(const LinerCoupler& coupler) : coupler_(coupler) {
  const cases::Case& c = coupler.liner_case();
  model_ = std::make_unique<structure::LinerModel>(coupler.mesh(), c.structure.materials,
                                                   c.structure.options, MPI_COMM_WORLD);
  // The same masses as the explicit liner's: the model's reactions and static solves see the
  // body forces the steps do.
  const ExchangePlan& plan = coupler.plan();
  if (plan.adds_mass())
    model_->scale_contact_surface_mass(plan.structure_time_step, plan.contact_stiffness,
                                       plan.contact_damping);
  sync();
}

LinerOutputModel::~LinerOutputModel() = default;

void LinerOutputModel::sync() {
  const structure::ExplicitLinerMeasures& measures = coupler_.measures();
  model_->set_stress_maxima(measures.cell_max_von_mises(), measures.cell_max_abs_pressure());
  const structure::ExplicitLiner& liner = coupler_.liner();
  if (synced_ && liner.state_revision() == synced_revision_)
    return;
  model_->set_state(liner.displacements(), liner.velocities());
  model_->set_frame(liner.frame());
  model_->set_surface_forces(liner.surface_forces());
  synced_revision_ = liner.state_revision();
  synced_ = true;
}

}  // namespace tumbler::coupling::exchange
