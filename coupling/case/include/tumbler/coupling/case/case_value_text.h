#pragma once
/// @file case_value_text.h
/// Internal: how a number is written into a case file's defaults and messages.

#include <sstream>
#include <string>

namespace tumbler::coupling::cases::detail {

/// Ten significant digits: defaults round-trip, and messages stay readable.
inline std::string str(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace tumbler::coupling::cases::detail
