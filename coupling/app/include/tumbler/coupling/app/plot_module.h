#pragma once
/// @file plot_module.h
/// The plotting module that `tumbler run` runs on its result (coupling/plot/, Python with numpy,
/// h5py and matplotlib). It is installed beside the program: <prefix>/bin/tumbler finds it in
/// <prefix>/share/tumbler/plot/, and the build tree's tumbler in <build>/share/tumbler/plot/.

#include <string>

namespace tumbler::coupling::app {

/// The plotting module's entry script beside the running program, or "" when none is there.
std::string find_plot_module();

/// Runs the plotting module on `result_file`, writing its PNGs to `directory`. Plots are an
/// extra: without /usr/bin/python3 nothing runs, and a failure is reported on stdout without
/// failing the run (the HDF5 result is complete by then).
void run_plot_module(const std::string& result_file, const std::string& directory);

}  // namespace tumbler::coupling::app
