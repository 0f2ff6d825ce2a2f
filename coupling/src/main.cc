/// @file main.cc
/// The `tumbler` program. Exit codes: 0 success; 1 the run failed; 2 bad case file or
/// parameter (nothing written); CLI11's own codes (105-110) for bad command-line syntax.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

#include "tumbler/coupling/case_parameters.h"
#include "tumbler/coupling/mill_run.h"

int main(int argc, char** argv) {
  CLI::App app{"Tumbler: mill charge (DEM) and liner simulator"};
  app.require_subcommand(1);
  std::string case_file;
  bool quiet = false;
  auto* run = app.add_subcommand(
      "run", "Run a case; without a file, the embedded default (the rigid pilot mill slice, short and coarse)");
  run->add_option("case", case_file, "Case file (.prm)");
  run->add_flag("--quiet", quiet, "No progress bar");
  auto* print = app.add_subcommand("print-parameters", "Print every parameter with its default, range and meaning");
  auto* show_default = app.add_subcommand("print-default-case", "Print the embedded default case file");
  CLI11_PARSE(app, argc, argv);

  using namespace tumbler::coupling;
  try {
    if (*print) {
      std::cout << describe_parameters();
      return 0;
    }
    if (*show_default) {
      std::cout << default_case_text();
      return 0;
    }
    const Case c = read_case(case_file);
    run_mill(c, !quiet);
    return 0;
  } catch (const CaseInputError& e) {
    std::fprintf(stderr, "tumbler: bad case: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tumbler: error: %s\n", e.what());
    return 1;
  }
}
