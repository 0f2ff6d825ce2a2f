#pragma once
// How the signal library writes a number into a message or a record's header. Private to
// coupling/signal.

#include <sstream>
#include <string>

namespace tumbler::coupling::signal::detail {

/// `digits` significant digits (6: messages; 9: header values that are read back).
inline std::string number(double x, int digits = 6) {
  std::ostringstream o;
  o.precision(digits);
  o << x;
  return o.str();
}

}  // namespace tumbler::coupling::signal::detail
