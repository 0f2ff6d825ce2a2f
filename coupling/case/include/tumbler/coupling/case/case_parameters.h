#pragma once
/// @file case_parameters.h
/// The case file (its grammar: parameter_tree.h): subsections Mill, Liner, Charge (mill_case.h),
/// Output (run_options.h), the deformable liner's Rubber, Insert, Liner mesh, Structure, Liner
/// load, Sensors (liner_case.h), and the two-way run's Coupling and Wear (coupling_case.h).

#include <stdexcept>
#include <string>
#include <vector>

#include "tumbler/coupling/case/coupling_case.h"
#include "tumbler/coupling/case/liner_case.h"
#include "tumbler/coupling/case/mill_case.h"
#include "tumbler/coupling/case/run_options.h"
#include "tumbler/coupling/case/slurry_case.h"

namespace tumbler::coupling::cases {

struct Case {
  MillCase mill;
  RunOptions run;
  LinerStructureCase
      structure;          ///< the deformable liner: Rubber, Insert, Liner mesh, Structure, ...
  CouplingCase coupling;  ///< Coupling, Wear
  SlurryCase slurry;      ///< Slurry
  std::string text;       ///< the case file as read (or the embedded default)
  std::string source;     ///< file name, or "embedded default"
};

/// Reads a case file, or the embedded default when `path` is empty. Every value is
/// checked against its pattern and range; a bad one throws CaseInputError with the
/// file, line, parameter and the allowed values.
Case read_case(const std::string& path);
/// A case from its text, read from `source` (a checkpoint's copy of its case): as read_case.
Case parse_case_text(const std::string& text, const std::string& source);

/// Every parameter with its default, pattern and meaning, in case-file syntax.
std::string describe_parameters();

/// The embedded default case (the pilot mill, short and coarse).
std::string default_case_text();

/// A bad case: the message already names the file, line and parameter.
class CaseInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Line of `set Name` inside `subsection` path "A/B/Name" in a case text, or 0.
int find_parameter_line(const std::string& text, const std::string& parameter_path);
/// The case text with every `set` of the parameter "A/B/Name" set to `value` instead (comments
/// on those lines dropped); std::invalid_argument if the text sets it nowhere.
std::string with_parameter(const std::string& text,
                           const std::string& parameter_path,
                           const std::string& value);

/// A file a case names, read when the case is built (a checkpoint carries a copy).
struct CaseInputFile {
  std::string parameter;  ///< "Liner mesh/Gmsh file", "Liner/Extra walls STL"
  std::string path;       ///< as the case names it
};
/// The files the case names, in the order above.
std::vector<CaseInputFile> case_input_files(const Case& c);

}  // namespace tumbler::coupling::cases
