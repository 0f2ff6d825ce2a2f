// The spellings of the liner's option enums (liner_types.h).

#include "tumbler/structure/liner_types.h"

namespace tumbler::structure {

const char* to_string(AxialConstraint a) {
  switch (a) {
    case AxialConstraint::plane_strain:
      return "plane strain";
    case AxialConstraint::free:
      return "free";
    case AxialConstraint::periodic:
      return "periodic";
  }
  return "?";
}
const char* to_string(ShellModel m) {
  return m == ShellModel::ring ? "ring" : "rigid";
}
const char* to_string(ShellSupport s) {
  return s == ShellSupport::heads ? "heads" : "free";
}
const char* to_string(InternalForceMethod m) {
  return m == InternalForceMethod::cell_loop ? "cell loop" : "matrix-free";
}
const char* to_string(ElementFormulation e) {
  return e == ElementFormulation::mean_dilatation ? "mean dilatation" : "full integration";
}
const char* to_string(LinearSolverKind k) {
  return k == LinearSolverKind::direct ? "direct" : "cg-amg";
}

}  // namespace tumbler::structure
