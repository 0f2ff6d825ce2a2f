#pragma once
/// @file plot_module.h
/// The plotting scripts that `tumbler run`, `tumbler signal` and `tumbler compare` run on their
/// results (coupling/plot/, Python with numpy, h5py and matplotlib). They are installed beside
/// the program: <prefix>/bin/tumbler finds them in <prefix>/share/tumbler/plot/, and the build
/// tree's tumbler in <build>/share/tumbler/plot/.

#include <string>
#include <vector>

namespace tumbler::coupling::app {

/// The plotting script `name` (plot_run.py, plot_signal.py) beside the running program, or ""
/// when none is there.
std::string find_plot_script(const std::string& name);

/// Runs the plotting script `name` with `arguments`. Plots are an extra: without
/// /usr/bin/python3 nothing runs, and a failure is reported on stdout, not thrown (the results
/// the plots are made from are complete by then). True when it ran and succeeded.
bool run_plot_script(const std::string& name, const std::vector<std::string>& arguments);

/// plot_run.py on a run's result file, writing its PNGs to `directory`.
void run_plot_module(const std::string& result_file, const std::string& directory);

}  // namespace tumbler::coupling::app
