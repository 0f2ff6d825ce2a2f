/// @file main.cc
/// The `tumbler` program. Exit codes: 0 success; 1 the run failed; 2 bad case file, parameter
/// or input file (nothing written); CLI11's own codes (105-110) for bad command-line syntax.
/// The lean build (no deal.II) has no `mesh` and `liner` commands: they are the deal.II model's.

#ifdef TUMBLER_WITH_DEAL_II
#include <deal.II/base/mpi.h>
#endif

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#ifdef TUMBLER_WITH_DEAL_II
#include "tumbler/coupling/app/liner_commands.h"
#endif
#include "tumbler/coupling/app/mill_run.h"
#include "tumbler/coupling/app/signal_commands.h"
#include "tumbler/coupling/case/case_parameters.h"

int main(int argc, char** argv) {
#ifdef TUMBLER_WITH_DEAL_II
  // MPI (and p4est) for the liner model; `mpirun -np N tumbler liner case.prm` splits the liner.
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
#endif
  CLI::App app{"Tumbler: mill charge (DEM) and liner simulator"};
  app.require_subcommand(1);
  std::string case_file;
  bool quiet = false;
  auto* run = app.add_subcommand("run",
                                 "Run a case; without a file, the embedded default (the rigid "
                                 "pilot mill slice, short and coarse)");
  run->add_option("case", case_file, "Case file (.prm)");
  run->add_flag("--quiet", quiet, "No progress bar");
  std::string checkpoint_file;
  auto* resume = app.add_subcommand(
      "resume",
      "Continue a run from its checkpoint (Output/Checkpoint interval) to its end, writing its "
      "result file whole");
  resume->add_option("checkpoint", checkpoint_file, "The run's checkpoint.h5")->required();
  resume->add_flag("--quiet", quiet, "No progress bar");
  auto* print = app.add_subcommand("print-parameters",
                                   "Print every parameter with its default, range and meaning");
  auto* show_default =
      app.add_subcommand("print-default-case", "Print the embedded default case file");
#ifdef TUMBLER_WITH_DEAL_II
  auto* mesh = app.add_subcommand("mesh",
                                  "Build the liner's hexahedral volume mesh; write it and its "
                                  "surface as VTU; print counts and quality");
  mesh->add_option("case", case_file, "Case file (.prm); without one, the embedded default");
  auto* liner = app.add_subcommand(
      "liner",
      "Solve the rubber liner alone under the case's Liner load (static or dynamic, no particles)");
  liner->add_option("case", case_file, "Case file (.prm); without one, the embedded default");
  liner->add_flag("--quiet", quiet, "Print nothing");
#endif

  namespace commands = tumbler::coupling::app;
  commands::SignalCommand signal;
  auto* signal_cmd = app.add_subcommand(
      "signal",
      "Synthetic sensor records of a coupled run, as a data-acquisition system makes them: CSV, "
      "HDF5 and PNG (docs/signals.md)");
  signal_cmd->add_option("result", signal.result_file, "The run's result file (.h5)")->required();
  signal_cmd->add_option("--sensor", signal.sensors,
                         "lifter_<k>[/<quantity>] or all (default: every lifter's deflection)");
  signal_cmd->add_option("--units", signal.daq.units,
                         "m, mm, um, N, kN, 1, ue or V (default: mm, N or ue)");
  signal_cmd->add_option("--gain", signal.daq.gain,
                         "V per SI unit for a record in V; else a factor (default 1)");
  signal_cmd->add_option("--offset", signal.daq.offset, "Added after the gain [record unit]");
  signal_cmd->add_option("--sample-rate", signal.daq.sample_rate_hz,
                         "[Hz] (default: the simulation's sensor rate)");
  signal_cmd->add_option("--filter-order", signal.daq.filter_order,
                         "Anti-alias Butterworth order, even 2-8; 0: none (default 4)");
  signal_cmd->add_option("--cutoff", signal.daq.cutoff_hz,
                         "Anti-alias -3 dB frequency [Hz] (default 0.4 x the sample rate)");
  signal_cmd->add_option("--noise", signal.daq.noise_rms, "White noise rms [record unit]");
  signal_cmd->add_option("--adc-bits", signal.daq.adc_bits, "ADC resolution; 0: none");
  signal_cmd->add_option("--adc-range", signal.daq.adc_range,
                         "ADC full scale +-this [record unit]");
  signal_cmd->add_option("--seed", signal.daq.seed, "Noise seed");
  signal_cmd->add_option("--out", signal.out_dir, "Directory (default: <result>_signals)");
  signal_cmd->add_flag("--partial", signal.partial,
                       "Also a run that has not finished (result.h5.partial): what it recorded");

  commands::CompareCommand compare;
  std::string calibration = "least-squares";
  auto* compare_cmd = app.add_subcommand(
      "compare",
      "A measured sensor record against a simulated one: features with their spread over "
      "passages, alignment, gain and offset, shape (docs/signals.md)");
  std::vector<std::string> compared;
  compare_cmd
      ->add_option("records", compared,
                   "SIMULATED... [MEASURED]: one or more simulated realisations (result files "
                   ".h5 or records .csv), then the measured record (.csv); without a measured "
                   "record (the last is a result file, or the only record), the simulated "
                   "features alone")
      ->required()
      ->expected(-1);
  compare_cmd->add_option("--sensor", compare.sensor,
                          "In a result file: lifter_<k>[/<quantity>] (default: the measured "
                          "record's, else the first lifter)");
  compare_cmd->add_flag("--pool-lifters", compare.pool_lifters,
                        "Every lifter's passages as the simulated ones (one lifter's spread "
                        "beside 12 times the passages)");
  compare_cmd->add_option("--calibration", calibration, "least-squares, baseline or none");
  compare_cmd->add_option("--max-shift", compare.options.max_shift_deg,
                          "Alignment searches +-this [deg] (default 30)");
  compare_cmd->add_option("--skip-revolutions", compare.skip_revolutions,
                          "In result files: leave out the passages of the first this many "
                          "revolutions at full speed (default 0)");
  compare_cmd->add_flag("--partial", compare.partial,
                        "Also runs that have not finished (result.h5.partial): their complete "
                        "passages so far");
  compare_cmd->add_option("--out", compare.out_dir,
                          "Directory (default: <measured>_compare, or <first simulated>_features)");
  CLI11_PARSE(app, argc, argv);
  signal.daq.gain_given = signal_cmd->count("--gain") > 0;

  namespace cases = tumbler::coupling::cases;
  try {
    if (*signal_cmd || *compare_cmd) {
      try {
        if (*signal_cmd) {
          commands::run_signal_command(signal);
        } else {
          compare.options.calibration = tumbler::coupling::signal::calibration_named(calibration);
          // The last record is the measured one when it is a record (.csv) after another.
          const std::string& last = compared.back();
          const bool measured = compared.size() > 1 && last.size() > 4 &&
                                last.compare(last.size() - 4, 4, ".csv") == 0;
          compare.measured = measured ? last : std::string();
          compare.simulated.assign(compared.begin(), compared.end() - (measured ? 1 : 0));
          commands::run_compare_command(compare);
        }
      } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "tumbler: bad input: %s\n", e.what());
        return 2;
      }
      return 0;
    }
    if (*print) {
      std::cout << cases::describe_parameters();
      return 0;
    }
    if (*show_default) {
      std::cout << cases::default_case_text();
      return 0;
    }
    if (*resume) {
      commands::resume_mill(checkpoint_file, !quiet);
      return 0;
    }
    const cases::Case c = cases::read_case(case_file);
#ifdef TUMBLER_WITH_DEAL_II
    if (*mesh) {
      commands::run_mesh_command(c, true);
      return 0;
    }
    if (*liner) {
      commands::run_liner(c, !quiet);
      return 0;
    }
#endif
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
