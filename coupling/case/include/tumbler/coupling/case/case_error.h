#pragma once
/// @file case_error.h
/// An error in a case: which parameter, and what is wrong with it.

#include <stdexcept>
#include <string>

namespace tumbler::coupling::cases {

class CaseError : public std::invalid_argument {
 public:
  /// @param parameter "Subsection/Name" as the case file spells it
  CaseError(std::string parameter, const std::string& message)
      : std::invalid_argument(message), parameter_(std::move(parameter)) {}
  const std::string& parameter() const noexcept { return parameter_; }

 private:
  std::string parameter_;
};

}  // namespace tumbler::coupling::cases
