#include "tumbler/coupling/signal/signal_units.h"

#include <stdexcept>
#include <vector>

namespace tumbler::coupling::signal {
namespace {

const std::vector<Unit>& units() {
  static const std::vector<Unit> list = {
      {"m", Dimension::length, 1.0},           {"mm", Dimension::length, 1e-3},
      {"um", Dimension::length, 1e-6},         {"N", Dimension::force, 1.0},
      {"kN", Dimension::force, 1e3},           {"1", Dimension::strain, 1.0},
      {"ue", Dimension::strain, 1e-6},         {"m/s2", Dimension::acceleration, 1.0},
      {"g", Dimension::acceleration, 9.80665}, {"V", Dimension::voltage, 1.0}};
  return list;
}

}  // namespace

Unit unit_named(const std::string& name, const std::string& where) {
  std::string known;
  for (const Unit& u : units()) {
    if (u.name == name)
      return u;
    known += (known.empty() ? "" : ", ") + u.name;
  }
  throw std::invalid_argument(where + ": unknown unit '" + name + "' (known: " + known +
                              "; ue is microstrain)");
}

Dimension quantity_dimension(const std::string& quantity, const std::string& where) {
  if (quantity == "deflection")
    return Dimension::length;
  if (quantity == "contact_force" || quantity == "section_force_tangential" ||
      quantity == "section_force_radial" || quantity == "contact_force_tangential" ||
      quantity == "contact_force_radial" || quantity == "contact_force_leading" ||
      quantity == "contact_force_top" || quantity == "contact_force_trailing")
    return Dimension::force;
  if (quantity == "strain" || quantity == "hoop_strain")
    return Dimension::strain;
  if (quantity == "bolt_load")
    return Dimension::force;
  if (quantity == "acceleration_radial" || quantity == "acceleration_tangential")
    return Dimension::acceleration;
  throw std::invalid_argument(where + ": unknown quantity '" + quantity +
                              "' (known: deflection, contact_force, contact_force_tangential, "
                              "contact_force_radial, contact_force_leading, contact_force_top, "
                              "contact_force_trailing, section_force_tangential, "
                              "section_force_radial, strain; on the shell acceleration_radial, "
                              "acceleration_tangential, hoop_strain, bolt_load)");
}

std::string default_unit(Dimension d) {
  switch (d) {
    case Dimension::length:
      return "mm";
    case Dimension::force:
      return "N";
    case Dimension::strain:
      return "ue";
    case Dimension::acceleration:
      return "m/s2";
    case Dimension::voltage:
      return "V";
  }
  return "";
}

std::string to_string(Dimension d) {
  switch (d) {
    case Dimension::length:
      return "length";
    case Dimension::force:
      return "force";
    case Dimension::strain:
      return "strain";
    case Dimension::acceleration:
      return "acceleration";
    case Dimension::voltage:
      return "voltage";
  }
  return "";
}

}  // namespace tumbler::coupling::signal
