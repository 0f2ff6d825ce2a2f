#include "tumbler/coupling/case/run_options.h"

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

#include "tumbler/coupling/case/case_error.h"
#include "tumbler/coupling/case/case_value_text.h"
#include "tumbler/coupling/case/parameter_tree.h"

namespace tumbler::coupling::cases {

execution::Backend chosen_backend(const std::string& choice, bool device_available) {
  return choice == "cuda" || (choice == "auto" && device_available) ? execution::Backend::cuda
                                                                    : execution::Backend::cpu;
}

using patterns::Anything;
using patterns::Bool;
using patterns::Double;
using patterns::Integer;

void declare_output(ParameterTree& prm) {
  using detail::str;
  const RunOptions r;
  prm.enter_subsection("Output");
  prm.declare_entry("Directory", r.output_directory, Anything(), "Created if missing.");
  prm.declare_entry("Sample interval", str(r.sample_interval), Double(1e-6, 100),
                    "Torque and power [s].");
  prm.declare_entry("Field interval", str(r.field_interval), Double(1e-6, 100),
                    "Polar-grid averaging [s].");
  prm.declare_entry("Frame interval", str(r.frame_interval), Double(0, 1e6),
                    "ParaView frames [s]; 0: none.");
  prm.declare_entry("Checkpoint interval", str(r.checkpoint_interval), Double(0, 1e6),
                    "The run's whole state to <Directory>/checkpoint.h5 every so much simulated "
                    "time [s], and at the end; `tumbler resume` continues from it. 0: none.");
  prm.declare_entry("Checkpoint wall interval", str(r.checkpoint_wall_interval), Double(0, 1e9),
                    "As Checkpoint interval, every so much wall time [s]. 0: none.");
  prm.declare_entry("Radial bins", std::to_string(r.radial_bins), Integer(2, 1000), "");
  prm.declare_entry("Angular bins", std::to_string(r.angular_bins), Integer(8, 3600), "");
  prm.declare_entry("Useful impact energy", str(r.useful_impact_energy), Double(0, 1e6), "[J]");
  prm.declare_entry("Plots", "true", Bool(),
                    "PNG plots from the HDF5 file (needs /usr/bin/python3).");
  prm.leave_subsection();
}

namespace {

/// Output/Directory: a folder that exists and can be written, or one that can be made (its
/// nearest existing parent a writable folder); checked before any work starts.
void check_output_directory(const std::string& dir) {
  namespace fs = std::filesystem;
  const char* p = "Output/Directory";
  if (dir.empty())
    throw CaseError(p, "empty; a folder for the results is needed (it is created if missing)");
  std::error_code ec;
  fs::path at = fs::absolute(dir, ec);
  if (ec)
    throw CaseError(p, "'" + dir + "': " + ec.message());
  // The folder itself, or the nearest parent that exists.
  while (!fs::exists(at, ec) && at.has_parent_path() && at.parent_path() != at)
    at = at.parent_path();
  if (!fs::is_directory(at, ec))
    throw CaseError(p, "'" + dir + "': '" + at.string() + "' exists and is not a folder");
  if (::access(at.c_str(), W_OK | X_OK) != 0)
    throw CaseError(p, "'" + dir + "': the folder '" + at.string() + "' cannot be written");
}

}  // namespace

void parse_output(ParameterTree& prm, RunOptions& r) {
  prm.enter_subsection("Output");
  r.output_directory = prm.get("Directory");
  r.sample_interval = prm.get_double("Sample interval");
  r.field_interval = prm.get_double("Field interval");
  r.frame_interval = prm.get_double("Frame interval");
  r.checkpoint_interval = prm.get_double("Checkpoint interval");
  r.checkpoint_wall_interval = prm.get_double("Checkpoint wall interval");
  r.radial_bins = prm.get_integer("Radial bins");
  r.angular_bins = prm.get_integer("Angular bins");
  r.useful_impact_energy = prm.get_double("Useful impact energy");
  r.plots = prm.get_bool("Plots");
  prm.leave_subsection();
  check_output_directory(r.output_directory);
}

}  // namespace tumbler::coupling::cases
