#include "tumbler/meshes/hex_mesh.h"

namespace tumbler::meshes {

const char* to_string(LinerBoundary boundary) {
  switch (boundary) {
    case LinerBoundary::bolted_face:
      return "bolted face";
    case LinerBoundary::contact_surface:
      return "contact surface";
    case LinerBoundary::axial_front:
      return "axial front";
    case LinerBoundary::axial_back:
      return "axial back";
  }
  return "unknown";
}

const char* to_string(LinerMaterial material) {
  switch (material) {
    case LinerMaterial::lifter:
      return "lifter";
    case LinerMaterial::plate:
      return "plate";
    case LinerMaterial::steel:
      return "steel";
  }
  return "unknown";
}

}  // namespace tumbler::meshes
