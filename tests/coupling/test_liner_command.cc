// The deformable liner's case subsections and the `tumbler mesh` / `tumbler liner` commands: bad
// values are answered with the parameter, the allowed range and the line before any work starts;
// a static and a dynamic load case run and write their results.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "test_work_dir.h"
#include "tumbler/coupling/app/liner_commands.h"
#include "tumbler/coupling/case/case_parameters.h"

namespace tumbler::coupling {
namespace {

using namespace cases;
using namespace app;

namespace fs = std::filesystem;

std::string write_case(const std::string& name, const std::string& body) {
  const std::string file = tumbler::test::test_file(name);
  std::ofstream(file) << body;
  return file;
}

std::string error_of(const std::string& body) {
  try {
    read_case(write_case("bad.prm", body));
  } catch (const CaseInputError& e) {
    return e.what();
  }
  return "";
}

/// A coarse liner, quick to solve.
const char* kCoarse = R"(subsection Mill
  set Length = 0.04
end
subsection Liner mesh
  set Profile element size = 0.03
  set Thickness element size = 0.02
  set Axial element size = 0.02
end
)";

TEST(LinerCase, RubberOutsideItsRangeIsNamedWithRangeAndLine) {
  std::string e = error_of("subsection Rubber\n  set Poisson's ratio = 0.6\nend\n");
  EXPECT_NE(e.find("Poisson's ratio"), std::string::npos) << e;
  EXPECT_NE(e.find("0.4999"), std::string::npos) << e;
  EXPECT_NE(e.find(":2: Rubber/Poisson's ratio: 0.6 is outside"), std::string::npos) << e;
  e = error_of("# Blatz-Ko needs nu > 0\nsubsection Rubber\n  set Poisson's ratio = 0\nend\n");
  EXPECT_NE(e.find("Rubber/Poisson's ratio"), std::string::npos) << e;
  EXPECT_NE(e.find(":3:"), std::string::npos) << e;
  e = error_of("subsection Rubber\n  set Model = mooney\nend\n");
  EXPECT_NE(e.find("blatz-ko|neo-hookean"), std::string::npos) << e;
}

TEST(LinerCase, SensorOnALifterThatDoesNotExist) {
  const std::string e = error_of("subsection Sensors\n  set Lifters = 0, 12\nend\n");
  EXPECT_NE(e.find("Sensors/Lifter"), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
  EXPECT_NE(e.find(":2:"), std::string::npos) << e;
}

TEST(LinerCase, MeshControlsAndFilesAreChecked) {
  std::string e =
      error_of("subsection Liner mesh\n  set Steel = insert\n  set Insert top = 0.09\nend\n");
  EXPECT_NE(e.find("Liner mesh/Insert top"), std::string::npos) << e;
  EXPECT_NE(e.find(":3:"), std::string::npos) << e;
  e = error_of("subsection Liner mesh\n  set Gmsh file = /nonexistent/liner.msh\nend\n");
  EXPECT_NE(e.find("Liner mesh/Gmsh file"), std::string::npos) << e;
  EXPECT_NE(e.find("cannot open"), std::string::npos) << e;
  e = error_of("subsection Liner load\n  set Load = line load\n  set Face = top\nend\n");
  EXPECT_NE(e.find("Liner load/Face"), std::string::npos) << e;
  e = error_of("subsection Sensors\n  set Section depth = 0.05\nend\n");
  EXPECT_NE(e.find("Sensors/Section depth"), std::string::npos) << e;
}

TEST(LinerCase, GmshFileWithoutContactSurfaceIsAClearError) {
  const std::string msh = write_case("no_contact.msh", R"($MeshFormat
2.2 0 8
$EndMeshFormat
$PhysicalNames
2
2 1 "bolted_face"
3 2 "lifter"
$EndPhysicalNames
$Nodes
8
1 0 0 0
2 1 0 0
3 1 1 0
4 0 1 0
5 0 0 1
6 1 0 1
7 1 1 1
8 0 1 1
$EndNodes
$Elements
2
1 3 2 1 1 1 2 3 4
2 5 2 2 1 1 2 3 4 5 6 7 8
$EndElements
)");
  // A bad case (exit 2), found when the case is read, with the parameter and its line.
  const std::string e = error_of(
      "# a .msh without a contact surface\nsubsection Liner mesh\n  set Gmsh file = " + msh +
      "\nend\n");
  EXPECT_NE(e.find("contact_surface"), std::string::npos) << e;
  EXPECT_NE(e.find("Liner mesh/Gmsh file"), std::string::npos) << e;
  EXPECT_NE(e.find(":3:"), std::string::npos) << e;
}

TEST(LinerCommand, StaticPressureOnALifterWritesResultsAndBalances) {
  const fs::path dir = tumbler::test::test_file("out");
  const Case c = read_case(write_case("static.prm", std::string(kCoarse) + R"(subsection Liner load
  set Lifter = 2
  set Magnitude = 40000
  set Load steps = 2
  set Gravity = false
end
subsection Sensors
  set Lifters = 2
end
subsection Output
  set Directory = )" + dir.string() + "\nend\n"));
  const LinerRunSummary s = run_liner(c, false);
  EXPECT_LT(s.tip_deflection, 0.0);  // pushed on its leading face, against the rotation
  for (int d = 0; d < 3; ++d)
    EXPECT_NEAR(s.bolted_reaction[d], s.applied_force[d],
                1e-6 * std::hypot(s.applied_force[0], s.applied_force[1]));
  EXPECT_GT(s.max_von_mises, 0.0);
  EXPECT_TRUE(fs::exists(dir / "liner.h5"));
  EXPECT_FALSE(fs::exists(dir / "liner.h5.partial"));
  EXPECT_TRUE(fs::exists(dir / "liner.pvd"));
  const std::string summary = run_mesh_command(c, false);
  EXPECT_NE(summary.find("minimum scaled Jacobian"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "liner_mesh.vtu"));
  EXPECT_TRUE(fs::exists(dir / "liner_surface.vtu"));
}

TEST(LinerCommand, DampedDynamicLoadApproachesTheStaticDeflection) {
  const fs::path dir = tumbler::test::test_file("out");
  const std::string load = R"(subsection Liner load
  set Lifter = 2
  set Load = line load
  set Magnitude = 2000
  set Gravity = false
  set Duration = 0.06
  set Ramp time = 0.01
  set Frame interval = 0
  set Sample interval = 0.001
end
subsection Structure
  set Rayleigh alpha = 600
end
subsection Sensors
  set Lifters = 2
end
subsection Output
  set Directory = )" + dir.string() +
                           "\nend\n";
  const Case statics = read_case(write_case("line_static.prm", std::string(kCoarse) + load));
  const LinerRunSummary s = run_liner(statics, false);
  std::string dynamic_text = std::string(kCoarse) + load;
  dynamic_text.replace(dynamic_text.find("set Lifter = 2"), 14,
                       "set Lifter = 2\n  set Analysis = dynamic");
  const Case dynamics = read_case(write_case("line_dynamic.prm", dynamic_text));
  const LinerRunSummary d = run_liner(dynamics, false);
  EXPECT_GT(d.steps, 100u);
  EXPECT_LT(s.tip_deflection, 0.0);
  EXPECT_NEAR(d.tip_deflection, s.tip_deflection, 0.02 * std::abs(s.tip_deflection));
}

}  // namespace
}  // namespace tumbler::coupling
