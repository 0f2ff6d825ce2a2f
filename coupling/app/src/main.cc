/// @file main.cc
/// The `tumbler` program. Exit codes: 0 success; 1 the run failed; 2 bad case file or
/// parameter (nothing written); CLI11's own codes (105-110) for bad command-line syntax.

#include <deal.II/base/mpi.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "tumbler/coupling/app/liner_commands.h"
#include "tumbler/coupling/app/mill_run.h"
#include "tumbler/coupling/case/case_parameters.h"

int main(int argc, char** argv) {
  // MPI (and p4est) for the liner model; `mpirun -np N tumbler liner case.prm` splits the liner.
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  CLI::App app{"Tumbler: mill charge (DEM) and liner simulator"};
  app.require_subcommand(1);
  std::string case_file;
  bool quiet = false;
  auto* run = app.add_subcommand("run",
                                 "Run a case; without a file, the embedded default (the rigid "
                                 "pilot mill slice, short and coarse)");
  run->add_option("case", case_file, "Case file (.prm)");
  run->add_flag("--quiet", quiet, "No progress bar");
  auto* print = app.add_subcommand("print-parameters",
                                   "Print every parameter with its default, range and meaning");
  auto* show_default =
      app.add_subcommand("print-default-case", "Print the embedded default case file");
  auto* mesh = app.add_subcommand("mesh",
                                  "Build the liner's hexahedral volume mesh; write it and its "
                                  "surface as VTU; print counts and quality");
  mesh->add_option("case", case_file, "Case file (.prm); without one, the embedded default");
  auto* liner = app.add_subcommand(
      "liner",
      "Solve the rubber liner alone under the case's Liner load (static or dynamic, no particles)");
  liner->add_option("case", case_file, "Case file (.prm); without one, the embedded default");
  liner->add_flag("--quiet", quiet, "Print nothing");
  CLI11_PARSE(app, argc, argv);

  namespace cases = tumbler::coupling::cases;
  namespace commands = tumbler::coupling::app;
  try {
    if (*print) {
      std::cout << cases::describe_parameters();
      return 0;
    }
    if (*show_default) {
      std::cout << cases::default_case_text();
      return 0;
    }
    const cases::Case c = cases::read_case(case_file);
    if (*mesh)
      commands::run_mesh_command(c, true);
    else if (*liner)
      commands::run_liner(c, !quiet);
    else
      commands::run_mill(c, !quiet);
    return 0;
  } catch (const cases::CaseInputError& e) {
    std::fprintf(stderr, "tumbler: bad case: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tumbler: error: %s\n", e.what());
    return 1;
  }
}
