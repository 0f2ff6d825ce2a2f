#pragma once
// The small mill of the coupled-run tests, as case-file text, and reading a case text through a
// file in the test's own folder.

#include <filesystem>
#include <fstream>
#include <string>

#include "test_work_dir.h"
#include "tumbler/coupling/case/case_parameters.h"

namespace tumbler::coupling::test {

namespace fs = std::filesystem;
using tumbler::test::TestWorkDir;

/// Writes `body` as `<dir>/<name>.prm` and reads it as a case file.
inline cases::Case read_text(const fs::path& dir,
                             const std::string& name,
                             const std::string& body) {
  fs::create_directories(dir);
  const std::string file = (dir / (name + ".prm")).string();
  std::ofstream(file) << body;
  return cases::read_case(file);
}
inline cases::Case read_text(const TestWorkDir& dir,
                             const std::string& name,
                             const std::string& body) {
  return read_text(dir.path(), name, body);
}

/// A small mill, quick to run: D = 0.6 m, a 0.06 m periodic slice, 6 lifters 0.04 m high with
/// lifter 0 at the bottom (sensor angle 90), 16 mm balls, a coarse rubber liner.
inline std::string small_mill(const std::string& output, const std::string& extra = "") {
  return R"(subsection Mill
  set Diameter = 0.6
  set Length = 0.06
  set Fraction of critical speed = 0
  set Settling time = 0.2
  set Spin-up time = 0
  set Revolutions = 0
end
subsection Liner
  set Plate thickness = 0.02
  set Lifter count = 6
  set Lifter height = 0.04
  set Lifter base width = 0.04
  set Lifter top width = 0.02
  set First lifter angle = 90
end
subsection Liner mesh
  set Profile element size = 0.02
  set Thickness element size = 0.01
  set Axial element size = 0.03
end
subsection Charge
  set Size classes = 0.016:1:steel
  set Filling = 0.15
end
subsection Coupling
  set Liner = deformable
end
subsection Sensors
  set Strain gauge position = 0.015, 0.005
  set Stress points = 0:-0.01
end
subsection Output
  set Directory = )" +
         output + R"(
  set Plots = false
  set Frame interval = 0
end
)" + extra;
}

}  // namespace tumbler::coupling::test
