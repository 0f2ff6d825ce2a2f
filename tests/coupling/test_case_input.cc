// Bad case files are answered before any work starts, with the parameter, the allowed
// values and the line, and leave no output behind (docs/case_files.md).

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "hdf5_readback.h"
#include "spawn_quietly.h"
#include "test_work_dir.h"
#include "tumbler/coupling/app/mill_run.h"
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

std::string error_of(const std::string& file) {
  try {
    const Case c = read_case(file);
    run_mill(c, false);
  } catch (const CaseInputError& e) {
    return e.what();
  }
  return "";
}

TEST(CaseInput, DefaultCaseParses) {
  const Case c = read_case("");
  EXPECT_EQ(c.source, "embedded default");
  EXPECT_EQ(c.mill.classes.size(), 2u);
  EXPECT_NEAR(c.mill.profile.liner_radius, 0.705, 1e-12);
}

TEST(CaseInput, UnknownParameterNamesItAndTheLine) {
  const std::string f =
      write_case("unknown.prm", "subsection Mill\n  set Diameter = 1.41\n  set Diamter = 2\nend\n");
  const std::string e = error_of(f);
  EXPECT_NE(e.find("Diamter"), std::string::npos) << e;
  EXPECT_NE(e.find("3"), std::string::npos) << e;
}

TEST(CaseInput, OutOfRangeValueNamesTheRange) {
  const std::string f = write_case("range.prm", "subsection Charge\n  set Filling = 0.9\nend\n");
  const std::string e = error_of(f);
  EXPECT_NE(e.find("Filling"), std::string::npos) << e;
  EXPECT_NE(e.find("0.6"), std::string::npos) << e;  // the allowed upper bound
  EXPECT_NE(e.find(":2: Charge/Filling: 0.9 is outside"), std::string::npos) << e;
}

// Every path is checked before any work: an empty output folder, one that cannot be made, an
// extra-walls STL that does not exist.
TEST(CaseInput, PathsAreCheckedBeforeAnyWork) {
  std::string e =
      error_of(write_case("empty_dir.prm", "subsection Output\n  set Directory =\nend\n"));
  EXPECT_NE(e.find("Output/Directory"), std::string::npos) << e;
  EXPECT_NE(e.find("empty"), std::string::npos) << e;
  EXPECT_NE(e.find(":2:"), std::string::npos) << e;
  const std::string file = tumbler::test::test_file("a_file");
  std::ofstream(file) << "not a folder\n";
  e = error_of(
      write_case("under_file.prm", "subsection Output\n  set Directory = " + file + "/out\nend\n"));
  EXPECT_NE(e.find("Output/Directory"), std::string::npos) << e;
  EXPECT_NE(e.find("is not a folder"), std::string::npos) << e;
  const std::string stl = tumbler::test::test_file("missing.stl");
  e = error_of(write_case("no_stl.prm", "subsection Liner\n  set Extra walls STL = " + stl +
                                            "\nend\nsubsection Output\n  set Directory = " +
                                            tumbler::test::test_file("out") + "\nend\n"));
  EXPECT_NE(e.find("Liner/Extra walls STL"), std::string::npos) << e;
  EXPECT_NE(e.find(stl), std::string::npos) << e;
  EXPECT_FALSE(std::filesystem::exists(tumbler::test::test_file("out")));
}

TEST(CaseInput, OverlappingLiftersAreRejectedWithTheLine) {
  const std::string dir = tumbler::test::test_file("out_overlap");
  const std::string f =
      write_case("overlap.prm",
                 "subsection Liner\n  set Lifter count = 12\n  set Lifter base width = 0.5\n"
                 "  set Lifter top width = 0.4\nend\nsubsection Output\n  set Directory = " +
                     dir + "\nend\n");
  const std::string e = error_of(f);
  EXPECT_NE(e.find("Liner/Lifter"), std::string::npos) << e;
  EXPECT_NE(e.find("overlap"), std::string::npos) << e;
  EXPECT_NE(e.find(":3:"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(dir)) << "no output may be left behind";
}

TEST(CaseInput, BallsWiderThanTheGapAreRejected) {
  const std::string f =
      write_case("gap.prm", "subsection Charge\n  set Size classes = 0.3:1:steel\nend\n");
  const std::string e = error_of(f);
  EXPECT_NE(e.find("Charge/Size classes"), std::string::npos) << e;
  EXPECT_NE(e.find("gap between lifters"), std::string::npos) << e;
}

TEST(CaseInput, FillThatDoesNotFitIsRejected) {
  const std::string f =
      write_case("fill.prm",
                 "subsection Charge\n  set Filling = 0.6\n  set Bed porosity = 0.2\n"
                 "  set Size classes = 0.03:1:steel\nend\n");
  const std::string e = error_of(f);
  EXPECT_NE(e.find("Charge/Filling"), std::string::npos) << e;
  EXPECT_NE(e.find("does not fit"), std::string::npos) << e;
  EXPECT_NE(e.find(":2:"), std::string::npos) << e;
}

TEST(CaseInput, StepAboveTheStableOneGivesTheStableValue) {
  const std::string f = write_case("step.prm", "subsection Charge\n  set Time step = 1e-3\nend\n");
  const std::string e = error_of(f);
  EXPECT_NE(e.find("Charge/Time step"), std::string::npos) << e;
  EXPECT_NE(e.find("stable step"), std::string::npos) << e;
}

/// The small wet mill of tests/cases/wet_small_mill.prm with further Slurry entries, its output
/// under `out`.
std::string wet_mill(const std::string& out, const std::string& slurry) {
  return "subsection Mill\n  set Diameter = 0.6\n  set Length = 0.06\n"
         "  set Fraction of critical speed = 0.75\nend\n"
         "subsection Liner\n  set Plate thickness = 0.02\n  set Lifter count = 6\n"
         "  set Lifter height = 0.04\n  set Lifter base width = 0.04\n"
         "  set Lifter top width = 0.02\nend\n"
         "subsection Charge\n  set Size classes = 0.010:1:steel\n  set Filling = 0.2\nend\n"
         "subsection Slurry\n  set Model = sph\n  set Particle spacing = 0.006\n" +
         slurry + "end\nsubsection Output\n  set Directory = " + out + "\nend\n";
}

TEST(CaseInput, BadSlurryIsRejectedBeforeTheChargeSettles) {
  const std::string out = tumbler::test::test_file("wet_out");
  struct Bad {
    std::string entries, parameter, why;
  };
  const Bad bad[] = {
      {"  set Sound speed = 5\n", "Slurry/Sound speed", "at least 47.29"},
      {"  set Particle spacing = 0.001\n", "Slurry/Particle spacing", "stable step"},
      {"  set Void filling = 5\n", "Slurry/Void filling", "more than 90%"},
      {"  set Porosity length = 0.005\n", "Slurry/Porosity length", "largest ball's diameter"},
  };
  for (const Bad& b : bad) {
    std::string body = wet_mill(out, b.entries);
    const std::string six_mm = "  set Particle spacing = 0.006\n", fill = "Filling = 0.2";
    if (b.parameter == "Slurry/Particle spacing")  // the entry replaces the 6 mm one
      body.replace(body.find(six_mm), six_mm.size(), "");
    if (b.parameter == "Slurry/Void filling")  // 5 times a 45% bed's voids: beyond the room
      body.replace(body.find(fill), fill.size(), "Filling = 0.45");
    const std::string e = error_of(write_case("bad_slurry.prm", body));
    EXPECT_NE(e.find(b.parameter), std::string::npos) << e;
    EXPECT_NE(e.find(b.why), std::string::npos) << e;
    EXPECT_FALSE(fs::exists(out)) << b.parameter << ": output written before the error";
  }
}

TEST(CaseInput, ProgramExitsWithTwoOnABadCase) {
  const std::string f = write_case("bad_exit.prm", "subsection Mill\n  set Nonsense = 1\nend\n");
  const int status =
      std::system((std::string(TUMBLER_EXECUTABLE) + " run " + f + " > /dev/null 2>&1").c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
}

// A run killed with SIGKILL leaves a readable result.h5.partial holding the series up to its
// last flush, whose /case says it is incomplete; no result.h5.
TEST(CaseInput, KilledRunLeavesAReadablePartialFile) {
  const std::string out = tumbler::test::test_file("out");
  const std::string f = write_case("killed.prm", default_case_text() +
                                                     "\nsubsection Mill\n  set Revolutions = 20\n"
                                                     "end\nsubsection Output\n  set Directory = " +
                                                     out + "\n  set Plots = false\nend\n");
  const pid_t pid = tumbler::test::spawn_quietly(TUMBLER_EXECUTABLE, {"run", f, "--quiet"});
  ASSERT_GE(pid, 0);
  // Until the series streamed out (one stream each 2 s of wall time) hold more than 10 samples,
  // however loaded the machine: the file is read as the run writes it (without HDF5's file
  // lock, which the writer holds; a read that catches a write half done is tried again). The
  // bound only keeps a hung run from hanging the suite.
  const std::string partial = out + "/result.h5.partial";
  setenv("HDF5_USE_FILE_LOCKING", "FALSE", 1);
  auto streamed_samples = [&partial]() -> long {
    if (!fs::exists(partial))
      return 0;
    H5E_auto2_t handler;
    void* data;
    H5Eget_auto2(H5E_DEFAULT, &handler, &data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    long n = 0;
    const hid_t f = H5Fopen(partial.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f >= 0) {
      const hid_t d = H5Dopen2(f, "/time_series/time", H5P_DEFAULT);
      if (d >= 0) {
        const hid_t space = H5Dget_space(d);
        n = space >= 0 ? long(H5Sget_simple_extent_npoints(space)) : 0;
        if (space >= 0)
          H5Sclose(space);
        H5Dclose(d);
      }
      H5Fclose(f);
    }
    H5Eset_auto2(H5E_DEFAULT, handler, data);
    return n;
  };
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::hours(1);
  while (streamed_samples() <= 10 && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it was killed";
  EXPECT_FALSE(fs::exists(out + "/result.h5"));
  ASSERT_TRUE(fs::exists(partial));
  const hid_t h = H5Fopen(partial.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(h, 0) << "the partial file cannot be opened";
  using namespace tumbler::test;
  EXPECT_NE(read_string_attr(h, "/case", "status").find("incomplete"), std::string::npos);
  const std::vector<double> t = read_array<double>(h, "/time_series/time", H5T_NATIVE_DOUBLE);
  const std::vector<double> p = read_array<double>(h, "/time_series/power", H5T_NATIVE_DOUBLE);
  EXPECT_GT(t.size(), 10u);
  EXPECT_EQ(p.size(), t.size());
  for (std::size_t i = 1; i < t.size(); ++i)
    EXPECT_GT(t[i], t[i - 1]) << "sample " << i;
  H5Fclose(h);
}

}  // namespace
}  // namespace tumbler::coupling
