#include "tumbler/coupling/app/plot_module.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace tumbler::coupling::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPython = "/usr/bin/python3";

/// A path quoted for the shell.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char ch : s)
    q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

}  // namespace

std::string find_plot_script(const std::string& name) {
  std::error_code error;
  const fs::path program = fs::read_symlink("/proc/self/exe", error);
  if (error)
    return "";
  const fs::path dir = program.parent_path();
  for (const fs::path& candidate :
       {dir / "share/tumbler/plot" / name, dir / "../share/tumbler/plot" / name})
    if (fs::exists(candidate, error))
      return fs::weakly_canonical(candidate, error).string();
  return "";
}

bool run_plot_script(const std::string& name, const std::vector<std::string>& arguments) {
  if (!fs::exists(kPython))
    return false;
  const std::string script = find_plot_script(name);
  if (script.empty()) {
    std::printf(
        "  (no plots: the plotting module is not installed beside the program; the "
        "results are complete)\n");
    return false;
  }
  std::string cmd = std::string(kPython) + " " + quoted(script);
  for (const std::string& a : arguments)
    cmd += " " + quoted(a);
  if (std::system(cmd.c_str()) != 0) {
    std::printf("  (plotting failed; the results are complete)\n");
    return false;
  }
  return true;
}

void run_plot_module(const std::string& result_file, const std::string& directory) {
  run_plot_script("plot_run.py", {result_file, "--out", directory});
}

}  // namespace tumbler::coupling::app
