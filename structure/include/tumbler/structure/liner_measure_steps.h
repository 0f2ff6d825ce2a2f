#pragma once
/// @file liner_measure_steps.h
/// Steps that both liner models' measures take alike (LinerModel and ExplicitLinerMeasures,
/// liner_measures.h), written once.

#include "tumbler/structure/liner_measures.h"
#include "tumbler/structure/mat3.h"

namespace tumbler::structure {

/// The largest magnitude of a Green strain component E = (F^T F - I) / 2 over a cell's 8 Gauss
/// points: whether the step margin takes the cell's tangent.
double largest_green_strain(const Mat3* F);

/// Completes a lifter sensor's reading from the section force [N] (shell frame): its tangential
/// and radial parts and the section's node count.
void set_section_force(const LifterSensorDefinition& definition,
                       const LifterSensorNodes& nodes,
                       const double force[3],
                       LifterSensorReading& reading);

}  // namespace tumbler::structure
