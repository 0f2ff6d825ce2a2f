// `tumbler resume`: a coupled run, dry or with its pulp, killed (SIGKILL) after a checkpoint and
// resumed from it ends with the uninterrupted run's result file and frames; the files its case
// names travel in the checkpoint; a checkpoint that cannot be resumed is a clear error before any
// work.

#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "small_mill_case.h"
#include "spawn_quietly.h"
#include "tumbler/coupling/io/checkpoint_file.h"

namespace tumbler::coupling {
namespace {

using namespace test;
namespace fs = std::filesystem;

/// The small mill turning at 70% of critical, the rubber deformable on the steel ring with its
/// sensors, 2 revolutions (1.57 s each) after 0.12 s of settling and spin-up, a frame every 0.5 s
/// and a checkpoint every 0.9 s.
std::string turning_small_mill(const std::string& out) {
  std::string text = small_mill(
      out, "subsection Shell\n  set Model = ring\n  set Sensor positions = 0, 90\nend\n");
  auto set = [&](const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
  };
  set("set Fraction of critical speed = 0", "set Fraction of critical speed = 0.7");
  set("set Settling time = 0.2", "set Settling time = 0.08");
  set("set Spin-up time = 0", "set Spin-up time = 0.04");
  set("set Revolutions = 0", "set Revolutions = 2");
  set("set Frame interval = 0", "set Frame interval = 0.5\n  set Checkpoint interval = 0.9");
  return text;
}

int run_program(const std::string& arguments, const std::string& log) {
  const int status = std::system(
      (std::string(TUMBLER_EXECUTABLE) + " " + arguments + " > " + log + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string text_of(const std::string& file) {
  std::ifstream f(file);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

/// Every numeric dataset of a file, as doubles, by path.
std::map<std::string, std::vector<double>> numeric_datasets(const std::string& file) {
  std::map<std::string, std::vector<double>> out;
  const hid_t h = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(h, 0) << file;
  auto visit = [](hid_t at, const char* name, const H5O_info_t* info, void* data) -> herr_t {
    if (info->type != H5O_TYPE_DATASET)
      return 0;
    const hid_t d = H5Dopen2(at, name, H5P_DEFAULT);
    const hid_t type = H5Dget_type(d);
    const H5T_class_t cls = H5Tget_class(type);
    if (cls == H5T_FLOAT || cls == H5T_INTEGER) {
      const hid_t space = H5Dget_space(d);
      std::vector<double> v(std::size_t(H5Sget_simple_extent_npoints(space)));
      if (!v.empty())
        H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
      H5Sclose(space);
      (*static_cast<std::map<std::string, std::vector<double>>*>(data))[name] = v;
    }
    H5Tclose(type);
    H5Dclose(d);
    return 0;
  };
  H5Ovisit2(h, H5_INDEX_NAME, H5_ITER_NATIVE, visit, &out, H5O_INFO_BASIC);
  H5Fclose(h);
  return out;
}

/// Runs `text_a` (output in `a`) to its end; runs `text_b`, the same case writing to `b`, kills it
/// (SIGKILL) at its first checkpoint at or after `kill_after` of simulated time, before its end,
/// and resumes it. Returns the simulated time it was killed at.
double run_kill_and_resume(const TestWorkDir& dir,
                           const std::string& text_a,
                           const std::string& text_b,
                           const std::string& b,
                           double kill_after) {
  const std::string case_a = dir.file("a.prm"), case_b = dir.file("b.prm");
  std::ofstream(case_a) << text_a;
  std::ofstream(case_b) << text_b;
  EXPECT_EQ(run_program("run " + case_a + " --quiet", dir.file("a.log")), 0)
      << text_of(dir.file("a.log"));

  const pid_t pid = tumbler::test::spawn_quietly(TUMBLER_EXECUTABLE, {"run", case_b, "--quiet"});
  EXPECT_GE(pid, 0);
  const std::string checkpoint = b + "/checkpoint.h5";
  auto checkpoint_time = [&] {
    try {
      return fs::exists(checkpoint) ? io::read_checkpoint(checkpoint).charge.time : 0.0;
    } catch (const std::exception&) {
      return 0.0;
    }
  };
  // Waits on the run's progress, not on the clock: a loaded machine only makes it later. The
  // bound is far beyond any machine and only keeps a hung run from hanging the suite.
  int status = 0;
  bool ended = false;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::hours(1);
  while (!(ended = waitpid(pid, &status, WNOHANG) == pid) && checkpoint_time() < kill_after &&
         std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (ended) {
    ADD_FAILURE() << "the run ended before it was killed";
    return 0;
  }
  EXPECT_EQ(kill(pid, SIGKILL), 0);
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status)) << "the run ended before it was killed";
  EXPECT_FALSE(fs::exists(b + "/result.h5"));
  const double killed_at = io::read_checkpoint(checkpoint).charge.time;
  EXPECT_GE(killed_at, kill_after);

  EXPECT_EQ(run_program("resume " + checkpoint + " --quiet", dir.file("b.log")), 0)
      << text_of(dir.file("b.log"));
  EXPECT_NE(text_of(dir.file("b.log")).find("resumed from"), std::string::npos);
  // The end's checkpoint replaced the one resumed from.
  EXPECT_GT(io::read_checkpoint(checkpoint).charge.time, killed_at);
  return killed_at;
}

/// Every numeric dataset of `b`'s result.h5 is `a`'s: the same bit for bit, but the collision
/// spectra and the wear within 1e-12 of their largest value (they add each contact's share with an
/// atomic sum, whose order, and so its last bits, no run keeps). Wall times are not compared.
void expect_same_results(const std::string& a, const std::string& b) {
  const auto want = numeric_datasets(a + "/result.h5"), got = numeric_datasets(b + "/result.h5");
  EXPECT_GT(want.size(), 100u);
  for (const auto& [name, values] : want) {
    if (name.rfind("performance", 0) == 0)
      continue;
    const auto it = got.find(name);
    ASSERT_NE(it, got.end()) << name << " is missing from the resumed run's result";
    ASSERT_EQ(it->second.size(), values.size()) << name;
    const bool atomic = name.rfind("spectra", 0) == 0 || name.rfind("wear", 0) == 0;
    double scale = 0;
    for (double v : values)
      scale = std::max(scale, std::abs(v));
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (atomic) {
        ASSERT_NEAR(it->second[i], values[i], 1e-12 * scale) << name << "[" << i << "]";
      } else if (!(std::isnan(values[i]) && std::isnan(it->second[i]))) {
        ASSERT_EQ(it->second[i], values[i]) << name << "[" << i << "]";
      }
    }
  }
}

/// The frames: numbered on, every one in the collections, the last particle frame the same bytes.
void expect_same_frames(const std::string& a,
                        const std::string& b,
                        const std::vector<std::string>& collections,
                        const std::string& last_at_least) {
  for (const std::string& collection : collections)
    EXPECT_EQ(text_of(b + "/" + collection), text_of(a + "/" + collection)) << collection;
  std::string last;
  for (const auto& e : fs::directory_iterator(a))
    if (e.path().extension() == ".vtp" && e.path().filename().string().rfind("particles_", 0) == 0)
      last = std::max(last, e.path().filename().string());
  ASSERT_FALSE(last.empty()) << "no particle frames";
  EXPECT_GE(last, last_at_least);  // frames before and after the kill
  EXPECT_EQ(text_of(b + "/" + last), text_of(a + "/" + last)) << last;
}

TEST(Resume, ARunKilledAfterACheckpointAndResumedEndsAsTheUninterruptedOne) {
  const TestWorkDir dir;
  const std::string a = dir.file("uninterrupted"), b = dir.file("killed");
  // Killed at its checkpoint after the first revolution at full speed (t = 1.8 s), with every
  // record and sum under way.
  const double killed_at =
      run_kill_and_resume(dir, turning_small_mill(a), turning_small_mill(b), b, 1.7);
  ASSERT_GT(killed_at, 1.7);
  const std::string checkpoint = b + "/checkpoint.h5";

  // A checkpoint whose state is not its case's (another liner mesh) is refused naming why, and
  // the results already there stay as they are.
  {
    io::RunCheckpoint other = io::read_checkpoint(checkpoint);
    const std::string from = "set Axial element size = 0.03", to = "set Axial element size = 0.02";
    other.case_text.replace(other.case_text.find(from), from.size(), to);
    io::write_checkpoint(dir.file("other.h5"), other);
    const auto written = fs::last_write_time(b + "/result.h5");
    EXPECT_NE(run_program("resume " + dir.file("other.h5"), dir.file("other.log")), 0);
    const std::string log = text_of(dir.file("other.log"));
    EXPECT_NE(log.find("does not fit its case"), std::string::npos) << log;
    EXPECT_NE(log.find("wall vertex count"), std::string::npos) << log;  // the charge checks first
    EXPECT_EQ(fs::last_write_time(b + "/result.h5"), written);
    EXPECT_FALSE(fs::exists(b + "/result.h5.partial"));
  }
  expect_same_frames(a, b, {"particles.pvd", "liner.pvd", "liner_surface.pvd"},
                     "particles_00005.vtp");
  expect_same_results(a, b);
}

/// The small mill, 8 cm long (the pulp's porosity length between the balls' diameter and a
/// quarter of the slice), with its pulp (8 mm SPH particles filled into the bed's voids when the
/// shell starts to turn) on the deformable rubber, 0.04 revolutions after the spin-up, a frame and
/// a checkpoint every 0.05 s.
std::string wet_small_mill(const std::string& out) {
  std::string text = turning_small_mill(out) +
                     "subsection Slurry\n  set Model = sph\n  set Particle spacing = 0.008\nend\n";
  auto set = [&](const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
  };
  set("set Length = 0.06", "set Length = 0.08");
  set("set Axial element size = 0.03", "set Axial element size = 0.04");
  set("set Revolutions = 2", "set Revolutions = 0.04");
  set("set Frame interval = 0.5\n  set Checkpoint interval = 0.9",
      "set Frame interval = 0.05\n  set Checkpoint interval = 0.05");
  return text;
}

TEST(Resume, ARunWithASlurryKilledAndResumedEndsAsTheUninterruptedOne) {
  const TestWorkDir dir;
  const std::string a = dir.file("uninterrupted"), b = dir.file("killed");
  // Killed at its checkpoint of t = 0.15 s: after the pulp's fill (t = 0.08 s) and the spin-up
  // (0.12 s), with the fields sampling, the fluid's step under way.
  const double killed_at = run_kill_and_resume(dir, wet_small_mill(a), wet_small_mill(b), b, 0.14);
  ASSERT_GT(killed_at, 0.14);
  const io::RunCheckpoint cp = io::read_checkpoint(b + "/checkpoint.h5");
  ASSERT_TRUE(cp.slurry && cp.slurry->filled);
  expect_same_frames(a, b, {"particles.pvd", "liner.pvd", "slurry.pvd"}, "particles_00002.vtp");
  expect_same_results(a, b);
  EXPECT_GT(numeric_datasets(a + "/result.h5").count("slurry/torque"), 0u);
}

// The files a case names travel in its checkpoint: resumed where the original is gone, the run
// rebuilds its walls from the checkpoint's copy, written beside the checkpoint.
TEST(Resume, ACheckpointCarriesTheFilesItsCaseNames) {
  const TestWorkDir dir;
  const std::string stl = dir.file("baffle.stl"), out = dir.file("out");
  // One small triangle at the mill's centre, clear of the settling charge.
  const std::string baffle =
      "solid baffle\n facet normal 0 0 1\n  outer loop\n   vertex -0.01 0 0.01\n"
      "   vertex 0.01 0 0.01\n   vertex 0 0.01 0.01\n  endloop\n endfacet\nendsolid baffle\n";
  std::ofstream(stl) << baffle;
  std::string text =
      small_mill(out, "subsection Liner\n  set Extra walls STL = " + stl + "\nend\n");
  text.replace(text.find("set Settling time = 0.2"), 23, "set Settling time = 0.02");
  text.replace(text.find("set Frame interval = 0"), 22,
               "set Frame interval = 0\n  set Checkpoint interval = 0.01");
  std::ofstream(dir.file("stl.prm")) << text;
  ASSERT_EQ(run_program("run " + dir.file("stl.prm") + " --quiet", dir.file("run.log")), 0)
      << text_of(dir.file("run.log"));
  fs::remove(stl);
  ASSERT_EQ(run_program("resume " + out + "/checkpoint.h5 --quiet", dir.file("resume.log")), 0)
      << text_of(dir.file("resume.log"));
  const std::string copy = out + "/checkpoint_inputs/0_baffle.stl";
  EXPECT_EQ(text_of(copy), baffle);
  EXPECT_NE(text_of(dir.file("resume.log")).find(copy), std::string::npos)
      << text_of(dir.file("resume.log"));
  // The resumed run's checkpoint names the copy, and carries it on.
  const io::RunCheckpoint cp = io::read_checkpoint(out + "/checkpoint.h5");
  ASSERT_EQ(cp.input_files.size(), 1u);
  EXPECT_EQ(cp.input_files[0].parameter, "Liner/Extra walls STL");
  EXPECT_EQ(cp.input_files[0].path, copy);
  EXPECT_EQ(std::string(cp.input_files[0].bytes.begin(), cp.input_files[0].bytes.end()), baffle);
}

TEST(Resume, FilesThatAreNoCheckpointsAreClearErrors) {
  const TestWorkDir dir;
  // No such file; a file that is no checkpoint.
  EXPECT_NE(run_program("resume " + dir.file("none.h5"), dir.file("none.log")), 0);
  EXPECT_NE(text_of(dir.file("none.log")).find("none.h5"), std::string::npos);
  std::ofstream(dir.file("case.prm")) << "subsection Mill\nend\n";
  EXPECT_NE(run_program("resume " + dir.file("case.prm"), dir.file("text.log")), 0);
  EXPECT_NE(text_of(dir.file("text.log")).find("case.prm"), std::string::npos);
}

}  // namespace
}  // namespace tumbler::coupling
