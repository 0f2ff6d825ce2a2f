#pragma once
/// @file signal_units.h
/// The units a sensor record may be written or read in, one list for `tumbler signal` and
/// `tumbler compare`: each belongs to a dimension and converts to SI by a factor. Volts are the
/// data-acquisition system's own unit: a record in V carries its gain (V per SI unit of the
/// quantity) or is calibrated against the simulated one.

#include <string>

namespace tumbler::coupling::signal {

enum class Dimension { length, force, strain, acceleration, voltage };

struct Unit {
  std::string name;  ///< as written in a record: m, mm, um, N, kN, 1, ue, m/s2, g, V
  Dimension dimension;
  double si_per_unit;  ///< value [SI] = value [unit] * si_per_unit (V: 1)
};

/// The unit of that name; std::invalid_argument naming `where` and listing the units known.
Unit unit_named(const std::string& name, const std::string& where);

/// The dimension of a recorded quantity (deflection: length; contact_force, section_force_*:
/// force; strain: strain); std::invalid_argument naming `where` for an unknown one.
Dimension quantity_dimension(const std::string& quantity, const std::string& where);

/// The unit a quantity is exported in unless told otherwise: mm, N, ue.
std::string default_unit(Dimension d);

std::string to_string(Dimension d);

}  // namespace tumbler::coupling::signal
