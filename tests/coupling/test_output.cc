// Tumbler - tests of the run's output: the HDF5 result file (written under
// a .partial name until finalize), VTK XML frames and collections, and the
// plot script that turns a result file into PNGs.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hdf5_readback.h"
#include "test_work_dir.h"
#include "tumbler/coupling/io/result_file.h"
#include "tumbler/coupling/io/vtk_output.h"
#include "tumbler/meshes/angle_convention.h"

namespace fs = std::filesystem;
using tumbler::coupling::io::ParticleFrame;
using tumbler::coupling::io::ResultFile;

namespace {

using tumbler::meshes::kPi;
using namespace tumbler::test;

// --- ResultFile -------------------------------------------------------------

// Text, float64 and int64 vectors, a matrix, attributes on groups and
// datasets and a series built by two appends: only the .partial file exists
// before finalize(), only the final file after; every value reads back
// exactly through the HDF5 C API.
TEST(ResultFile, WritesEverythingAndRenamesOnFinalize) {
  TestWorkDir dir;
  const std::string path = dir.file("run.h5");
  const std::string text = "mill:\n  diameter: 4.2  # m\n  name: \"Küppersbusch\"\n";
  const std::vector<double> vec = {1.5, -2.25, 1e-300, kPi, 0.1};
  const std::vector<long long> ints = {1, -2, 1LL << 40, -(1LL << 62)};
  const std::vector<double> mat = {0.0, 0.1, 0.2, 1.0, 1.1, 1.2};
  {
    ResultFile f(path);
    EXPECT_EQ(f.path(), path);
    EXPECT_EQ(f.partial_path(), path + ".partial");
    f.write_text("/case/parameters", text);
    f.set_attribute("/case", "backend", "cpu-openmp");
    f.set_attribute("/case", "tumbler_version", "0.1.0");
    f.write_vector("/spectra/bin_edges", vec, "J");
    f.write_vector("counts/ints", ints);  // no leading '/', no units
    f.write_matrix("/charge_field/solid_fraction", 2, 3, mat, "-");
    f.set_attribute("/power", "mean_net_power_W", 1234.5);  // creates the group
    f.set_attribute("/power", "mean_net_power_W", 2345.5);  // replaces it
    f.set_attribute("/spectra/bin_edges", "scale", 2.0);    // on a dataset
    f.append("/time_series/time", {0.0, 0.1}, "s");
    f.append("/time_series/time", {0.2, 0.3, 0.4});
    f.append("/time_series/empty", {}, "W");
    f.flush();

    EXPECT_TRUE(fs::exists(path + ".partial"));
    EXPECT_FALSE(fs::exists(path));
    EXPECT_FALSE(f.finalized());
    EXPECT_EQ(f.finalize(), path);
    EXPECT_TRUE(f.finalized());
    EXPECT_EQ(f.finalize(), path);  // second call: only returns the path
  }
  EXPECT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".partial"));

  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  EXPECT_EQ(read_text(file, "/case/parameters"), text);
  EXPECT_EQ(read_string_attr(file, "/case", "backend"), "cpu-openmp");
  EXPECT_EQ(read_string_attr(file, "/case", "tumbler_version"), "0.1.0");

  EXPECT_EQ(dims_of(file, "/spectra/bin_edges"), std::vector<hsize_t>{vec.size()});
  EXPECT_EQ(read_array<double>(file, "/spectra/bin_edges", H5T_NATIVE_DOUBLE), vec);
  EXPECT_EQ(read_string_attr(file, "/spectra/bin_edges", "units"), "J");
  EXPECT_EQ(read_double_attr(file, "/spectra/bin_edges", "scale"), 2.0);

  EXPECT_EQ(read_array<long long>(file, "/counts/ints", H5T_NATIVE_LLONG), ints);
  EXPECT_FALSE(has_attr(file, "/counts/ints", "units"));
  {
    const hid_t d = H5Dopen2(file, "/counts/ints", H5P_DEFAULT);
    const hid_t t = H5Dget_type(d);
    EXPECT_EQ(H5Tget_class(t), H5T_INTEGER);
    EXPECT_EQ(H5Tget_size(t), 8u);
    EXPECT_EQ(H5Tget_sign(t), H5T_SGN_2);
    H5Tclose(t);
    H5Dclose(d);
  }

  EXPECT_EQ(dims_of(file, "/charge_field/solid_fraction"), (std::vector<hsize_t>{2, 3}));
  EXPECT_EQ(read_array<double>(file, "/charge_field/solid_fraction", H5T_NATIVE_DOUBLE), mat);
  EXPECT_EQ(read_string_attr(file, "/charge_field/solid_fraction", "units"), "-");

  EXPECT_EQ(read_double_attr(file, "/power", "mean_net_power_W"), 2345.5);

  EXPECT_EQ(read_array<double>(file, "/time_series/time", H5T_NATIVE_DOUBLE),
            (std::vector<double>{0.0, 0.1, 0.2, 0.3, 0.4}));
  EXPECT_EQ(read_string_attr(file, "/time_series/time", "units"), "s");
  EXPECT_EQ(dims_of(file, "/time_series/empty"), std::vector<hsize_t>{0});
  H5Fclose(file);
}

// A ResultFile destroyed without finalize() (a run that threw) leaves only
// the .partial file, and nothing at the final path.
TEST(ResultFile, DestroyedWithoutFinalizeLeavesOnlyPartial) {
  TestWorkDir dir;
  const std::string path = dir.file("run.h5");
  {
    ResultFile f(path);
    f.write_vector("/x", std::vector<double>{1.0, 2.0});
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(fs::exists(path + ".partial"));
}

// A file left at the final path by an earlier run is removed when the new
// run's file is created, so a crash of the new run cannot leave the old
// result looking like the new one.
TEST(ResultFile, RemovesEarlierFileAtFinalPath) {
  TestWorkDir dir;
  const std::string path = dir.file("run.h5");
  std::ofstream(path) << "old result";
  ASSERT_TRUE(fs::exists(path));
  ResultFile f(path);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(fs::exists(path + ".partial"));
}

// A process that dies without closing the file (crash, kill) still leaves
// every appended value readable in the .partial file: append() flushes.
TEST(ResultFile, AppendedSeriesSurviveACrash) {
  TestWorkDir dir;
  const std::string path = dir.file("run.h5");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    try {
      auto* f = new ResultFile(path);  // never deleted: no destructor runs
      f->write_text("/case/parameters", "crash test");
      f->append("/time_series/power", {1.0, 2.0, 3.0}, "W");
      f->append("/time_series/power", {4.0});
    } catch (...) {
      std::_Exit(1);
    }
    std::_Exit(42);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 42);
  EXPECT_FALSE(fs::exists(path));
  const std::string partial = path + ".partial";
  ASSERT_TRUE(fs::exists(partial));
  const hid_t file = H5Fopen(partial.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  EXPECT_EQ(read_array<double>(file, "/time_series/power", H5T_NATIVE_DOUBLE),
            (std::vector<double>{1.0, 2.0, 3.0, 4.0}));
  EXPECT_EQ(read_text(file, "/case/parameters"), "crash test");
  H5Fclose(file);
}

// Writing a dataset that exists throws (naming file and dataset), as do
// appending to a dataset that is not a series, a matrix of the wrong size
// and any write after finalize().
TEST(ResultFile, ErrorsThrow) {
  TestWorkDir dir;
  const std::string path = dir.file("run.h5");
  ResultFile f(path);
  f.write_vector("/a/b", std::vector<double>{1.0});
  try {
    f.write_vector("/a/b", std::vector<double>{2.0});
    FAIL() << "writing /a/b twice did not throw";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("run.h5.partial"), std::string::npos) << msg;
    EXPECT_NE(msg.find("/a/b"), std::string::npos) << msg;
    std::printf("message: %s\n", msg.c_str());
  }
  try {
    f.write_vector("/a/b/c", std::vector<double>{1.0});
  } catch (const std::runtime_error& e) {
    std::printf("message: %s\n", e.what());
  }
  EXPECT_THROW(f.write_text("/a/b", "x"), std::runtime_error);
  EXPECT_THROW(f.write_vector("/a/b", std::vector<long long>{1}), std::runtime_error);
  EXPECT_THROW(f.write_matrix("/a", 1, 1, {1.0}), std::runtime_error);  // a group
  EXPECT_THROW(f.append("/a/b", {1.0}), std::runtime_error);            // not a series
  EXPECT_THROW(f.write_vector("/a/b/c", std::vector<double>{1.0}), std::runtime_error);
  EXPECT_THROW(f.write_matrix("/m", 2, 2, {1.0, 2.0, 3.0}), std::runtime_error);
  f.append("/s", {1.0});
  EXPECT_THROW(f.write_vector("/s", std::vector<double>{1.0}), std::runtime_error);
  f.finalize();
  EXPECT_THROW(f.write_text("/t", "x"), std::runtime_error);
  EXPECT_THROW(f.append("/s", {2.0}), std::runtime_error);
  EXPECT_THROW(f.set_attribute("/", "x", 1.0), std::runtime_error);
  EXPECT_THROW(f.flush(), std::runtime_error);
}

// A file that cannot be created (missing folder) throws, naming the file.
TEST(ResultFile, CannotCreateThrows) {
  TestWorkDir dir;
  const std::string path = dir.file("no/such/folder/run.h5");
  try {
    ResultFile f(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    std::printf("message: %s\n", e.what());
  }
}

// --- VTK --------------------------------------------------------------------

vtkSmartPointer<vtkPolyData> read_vtp(const std::string& path) {
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkSmartPointer<vtkPolyData> out = reader->GetOutput();
  return out;
}

// A 3-particle frame reads back with vtkXMLPolyDataReader: point count and
// coordinates, velocity, radius, diameter, material and id; no .partial left.
TEST(VtkOutput, ParticlesRoundTrip) {
  TestWorkDir dir;
  const std::string path = dir.file("particles_000001.vtp");
  ParticleFrame frame;
  frame.position = {{0.1, 0.2, 0.3}, {-1.0, 2.5, 1e-9}, {3.0, -4.0, 5.0}};
  frame.velocity = {{1.0, 0.0, 0.0}, {0.0, -2.0, 0.0}, {0.5, 0.25, 0.125}};
  frame.radius = {0.01, 0.02, 0.04};
  frame.material = {0, 1, 1};
  frame.id = {7, 8, 9};
  tumbler::coupling::io::write_particles_vtp(path, frame);
  EXPECT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".partial"));

  auto poly = read_vtp(path);
  ASSERT_EQ(poly->GetNumberOfPoints(), 3);
  EXPECT_EQ(poly->GetNumberOfVerts(), 3);
  for (vtkIdType i = 0; i < 3; ++i) {
    double p[3];
    poly->GetPoint(i, p);
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(p[k], frame.position[i][k]) << i << "," << k;
  }
  vtkPointData* pd = poly->GetPointData();
  vtkDataArray* vel = pd->GetArray("velocity");
  ASSERT_NE(vel, nullptr);
  EXPECT_EQ(vel->GetNumberOfComponents(), 3);
  for (vtkIdType i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(vel->GetComponent(i, k), frame.velocity[i][k]);
  }
  vtkDataArray* diameter = pd->GetArray("diameter");
  vtkDataArray* radius = pd->GetArray("radius");
  vtkDataArray* id = pd->GetArray("id");
  vtkDataArray* material = pd->GetArray("material");
  ASSERT_TRUE(diameter && radius && id && material);
  for (vtkIdType i = 0; i < 3; ++i) {
    EXPECT_EQ(radius->GetTuple1(i), frame.radius[i]);
    EXPECT_EQ(diameter->GetTuple1(i), 2.0 * frame.radius[i]);
    EXPECT_EQ(id->GetTuple1(i), frame.id[i]);
    EXPECT_EQ(material->GetTuple1(i), frame.material[i]);
  }
}

// Further named scalars (the slurry's pressure and density) read back under their names, and one
// of the wrong length is refused.
TEST(VtkOutput, ParticlesWithNamedScalars) {
  TestWorkDir dir;
  const std::string path = dir.file("slurry_00000.vtp");
  ParticleFrame frame;
  frame.position = {{0.0, 0.0, 0.0}, {0.01, 0.0, 0.0}};
  frame.scalars = {{"pressure", {120.5, 0.0}}, {"density", {1799.0, 1801.0}}};
  tumbler::coupling::io::write_particles_vtp(path, frame);
  auto poly = read_vtp(path);
  vtkDataArray* pressure = poly->GetPointData()->GetArray("pressure");
  vtkDataArray* density = poly->GetPointData()->GetArray("density");
  ASSERT_TRUE(pressure && density);
  EXPECT_EQ(pressure->GetTuple1(0), 120.5);
  EXPECT_EQ(density->GetTuple1(1), 1801.0);
  frame.scalars = {{"pressure", {1.0}}};
  EXPECT_THROW(tumbler::coupling::io::write_particles_vtp(dir.file("bad.vtp"), frame),
               std::exception);
}

// Optional particle arrays may be left empty: only positions are written.
TEST(VtkOutput, ParticlesPositionsOnly) {
  TestWorkDir dir;
  const std::string path = dir.file("p.vtp");
  ParticleFrame frame;
  frame.position = {{1.0, 2.0, 3.0}};
  tumbler::coupling::io::write_particles_vtp(path, frame);
  auto poly = read_vtp(path);
  EXPECT_EQ(poly->GetNumberOfPoints(), 1);
  EXPECT_EQ(poly->GetPointData()->GetNumberOfArrays(), 0);
}

// A 2-triangle surface reads back: vertex count and coordinates, 2 polys with
// the right vertex indices, and the cell array.
TEST(VtkOutput, SurfaceRoundTrip) {
  TestWorkDir dir;
  const std::string path = dir.file("liner.vtp");
  const std::vector<std::array<double, 3>> v = {
      {0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {1.0, 1.0, 0.0}, {0.0, 1.0, 0.25}};
  const std::vector<std::array<int, 3>> tri = {{0, 1, 2}, {0, 2, 3}};
  tumbler::coupling::io::write_surface_vtp(
      path, v, tri, {{"wear_rate", {1.25e-9, 3.5e-9}}, {"pressure", {1.0, 2.0}}});
  EXPECT_FALSE(fs::exists(path + ".partial"));
  auto poly = read_vtp(path);
  ASSERT_EQ(poly->GetNumberOfPoints(), 4);
  ASSERT_EQ(poly->GetNumberOfPolys(), 2);
  for (vtkIdType i = 0; i < 4; ++i) {
    double p[3];
    poly->GetPoint(i, p);
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(p[k], v[i][k]);
  }
  vtkCellArray* polys = poly->GetPolys();
  for (vtkIdType c = 0; c < 2; ++c) {
    vtkIdType npts = 0;
    const vtkIdType* pts = nullptr;
    polys->GetCellAtId(c, npts, pts);
    ASSERT_EQ(npts, 3);
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(pts[k], tri[c][k]);
  }
  vtkDataArray* wear = poly->GetCellData()->GetArray("wear_rate");
  ASSERT_NE(wear, nullptr);
  EXPECT_EQ(wear->GetNumberOfTuples(), 2);
  EXPECT_EQ(wear->GetTuple1(0), 1.25e-9);
  EXPECT_EQ(wear->GetTuple1(1), 3.5e-9);
}

// Inconsistent input throws instead of writing a broken file.
TEST(VtkOutput, BadInputThrows) {
  TestWorkDir dir;
  ParticleFrame frame;
  frame.position = {{0, 0, 0}, {1, 1, 1}};
  frame.radius = {0.1};
  EXPECT_THROW(tumbler::coupling::io::write_particles_vtp(dir.file("a.vtp"), frame),
               std::runtime_error);
  EXPECT_THROW(
      tumbler::coupling::io::write_surface_vtp(dir.file("b.vtp"), {{0, 0, 0}}, {{0, 1, 2}}, {}),
      std::runtime_error);
  EXPECT_THROW(
      tumbler::coupling::io::write_surface_vtp(dir.file("c.vtp"), {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
                                               {{0, 1, 2}}, {{"x", {1.0, 2.0}}}),
      std::runtime_error);
  EXPECT_FALSE(fs::exists(dir.file("a.vtp")));
  EXPECT_FALSE(fs::exists(dir.file("b.vtp")));
  EXPECT_FALSE(fs::exists(dir.file("c.vtp")));
  // An unwritable place throws too.
  frame.radius.clear();
  try {
    tumbler::coupling::io::write_particles_vtp(dir.file("no/such/dir/p.vtp"), frame);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no/such/dir/p.vtp"), std::string::npos) << e.what();
    std::printf("message: %s\n", e.what());
  }
}

// write_pvd writes one <DataSet> per frame with its timestep and file name
// (absolute names made relative to the .pvd's folder), and no .partial.
TEST(VtkOutput, PvdHasOneDataSetPerFrame) {
  TestWorkDir dir;
  const std::string path = dir.file("particles.pvd");
  tumbler::coupling::io::write_pvd(
      path, {{0.0, "frames/p_0.vtp"}, {0.05, "frames/p_1.vtp"}, {0.1, dir.file("frames/p_2.vtp")}});
  EXPECT_FALSE(fs::exists(path + ".partial"));
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string xml = ss.str();
  EXPECT_NE(xml.find("type=\"Collection\""), std::string::npos);
  const std::regex dataset("<DataSet timestep=\"([^\"]*)\"[^>]*file=\"([^\"]*)\"");
  std::vector<std::pair<double, std::string>> found;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), dataset);
       it != std::sregex_iterator(); ++it) {
    found.emplace_back(std::stod((*it)[1].str()), (*it)[2].str());
  }
  ASSERT_EQ(found.size(), 3u) << xml;
  EXPECT_EQ(found[0].second, "frames/p_0.vtp");
  EXPECT_EQ(found[1].first, 0.05);
  EXPECT_EQ(found[2].second, "frames/p_2.vtp");
}

// --- plot script ------------------------------------------------------------

bool have_python_with_h5py() {
  if (::access("/usr/bin/python3", X_OK) != 0)
    return false;
  return std::system("/usr/bin/python3 -c 'import h5py, numpy, matplotlib' >/dev/null 2>&1") == 0;
}

// Runs plot_run.py; returns its exit code, output in *log.
int run_plot(const TestWorkDir& dir,
             const std::string& file,
             const std::string& out,
             std::string* log) {
  const std::string log_path = dir.file("plot.log");
  const std::string cmd = "MPLCONFIGDIR='" + (dir.file("mplconfig")) + "' /usr/bin/python3 '" +
                          std::string(TUMBLER_PLOT_SCRIPT) + "' '" + file + "' --out '" + out +
                          "' >'" + log_path + "' 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(log_path);
  std::stringstream ss;
  ss << in.rdbuf();
  *log = ss.str();
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Writes a result file in the documented layout with made-up but plausible
// numbers: 3 revolutions, two pair types with collisions and one without.
void write_fake_result(const std::string& path, bool with_charge_field, bool with_spectra) {
  ResultFile f(path);
  f.write_text("/case/parameters", "mill: {diameter: 1.0, length: 4.0}\n");
  f.set_attribute("/case", "tumbler_version", "0.1.0");
  f.set_attribute("/case", "backend", "cpu");
  f.set_attribute("/case", "precision", "double");
  f.set_attribute("/case", "device", "test");

  const double omega = 2.0 * kPi * 0.75;  // 45 rpm
  const double slice = 0.5, full = 4.0;
  std::mt19937 rng(12345);
  std::normal_distribution<double> noise(0.0, 300.0);
  std::vector<double> t, rev, torque, power, power_full;
  for (int i = 0; i <= 400; ++i) {
    const double ti = 0.01 * i;
    const double settle = 1.0 - std::exp(-ti / 0.4);
    const double tq = -(2500.0 * settle + 200.0 * std::sin(9.0 * ti) + noise(rng));
    t.push_back(ti);
    rev.push_back(omega * ti / (2.0 * kPi));
    torque.push_back(tq);
    power.push_back(-tq * omega);
    power_full.push_back(-tq * omega * full / slice);
  }
  // Two appends, as the run does.
  f.append("/time_series/time", std::vector<double>(t.begin(), t.begin() + 200), "s");
  f.append("/time_series/time", std::vector<double>(t.begin() + 200, t.end()));
  f.append("/time_series/revolutions", rev, "-");
  f.append("/time_series/torque", torque, "N m");
  f.append("/time_series/power", power, "W");
  f.append("/time_series/power_full_length", power_full, "W");

  std::vector<double> rev_mean;
  for (int r = 0; r < 3; ++r) {
    double s = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (rev[i] >= r && rev[i] < r + 1) {
        s += power_full[i];
        ++n;
      }
    }
    rev_mean.push_back(n ? s / n : 0.0);
  }
  f.write_vector("/power/revolution_mean", rev_mean, "W");
  f.set_attribute("/power", "mean_net_power_W", 0.5 * (rev_mean[1] + rev_mean[2]));
  f.set_attribute("/power", "slice_length_m", slice);
  f.set_attribute("/power", "full_length_m", full);

  if (with_spectra) {
    const int bins = 24;
    std::vector<double> edges;
    for (int i = 0; i <= bins; ++i)
      edges.push_back(1e-7 * std::pow(10.0, 8.0 * i / bins));
    f.write_vector("/spectra/bin_edges", edges, "J");
    const double threshold = 1e-2;
    f.set_attribute("/spectra", "useful_threshold_J", threshold);
    struct Pair {
      const char* name;
      double scale, centre;
    };
    for (const Pair& p : {Pair{"ball-ball", 5e5, 1e-4}, Pair{"ball-liner", 4e4, 1e-3},
                          Pair{"ball-lifter", 0.0, 1e-2}}) {
      std::vector<double> nc, ne, sc, se;
      double total_n = 0, total_s = 0, useful_e = 0, useful_c = 0;
      for (int i = 0; i < bins; ++i) {
        const double e = std::sqrt(edges[i] * edges[i + 1]);
        const double x = std::log10(e / p.centre);
        const double c = std::floor(p.scale * std::exp(-0.5 * x * x / 0.8));
        const double cs = std::floor(0.7 * p.scale * std::exp(-0.5 * (x + 0.7) * (x + 0.7) / 0.6));
        nc.push_back(c);
        ne.push_back(c * e);
        sc.push_back(cs);
        se.push_back(cs * e * 0.2);
        total_n += c * e;
        total_s += cs * e * 0.2;
        if (edges[i] >= threshold) {
          useful_e += c * e;
          useful_c += c;
        }
      }
      const std::string g = std::string("/spectra/") + p.name;
      f.write_vector(g + "/normal_count", nc, "-");
      f.write_vector(g + "/normal_energy", ne, "J");
      f.write_vector(g + "/shear_count", sc, "-");
      f.write_vector(g + "/shear_energy", se, "J");
      f.set_attribute(g, "useful_share", total_n > 0 ? useful_e / total_n : 0.0);
      f.set_attribute(g, "useful_count", useful_c);
      f.set_attribute(g, "total_normal_energy_J", total_n);
      f.set_attribute(g, "total_shear_energy_J", total_s);
    }
  }

  if (with_charge_field) {
    const std::size_t nr = 12, na = 72;
    std::vector<double> r_edges, a_edges, sf, vr, vt;
    for (std::size_t i = 0; i <= nr; ++i)
      r_edges.push_back(0.5 * i / nr);
    for (std::size_t j = 0; j <= na; ++j)
      a_edges.push_back(360.0 * j / na);
    const double toe = 45.0, shoulder = 215.0;
    for (std::size_t i = 0; i < nr; ++i) {
      const double r = 0.5 * (r_edges[i] + r_edges[i + 1]);
      for (std::size_t j = 0; j < na; ++j) {
        const double a = 0.5 * (a_edges[j] + a_edges[j + 1]);
        // Charge between toe and shoulder (through 6 o'clock = 90 deg),
        // deeper near the shell.
        const bool in_charge = a >= toe && a <= shoulder;
        const double depth = in_charge ? std::sin(kPi * (a - toe) / (shoulder - toe)) : 0.0;
        const double s = (r > 0.5 - 0.3 * depth) ? 0.6 : 0.02 * depth;
        sf.push_back(s);
        vr.push_back(0.0);
        vt.push_back(s > 0.1 ? omega * r : -1.0);
      }
    }
    f.write_vector("/charge_field/radius_edges", r_edges, "m");
    f.write_vector("/charge_field/angle_edges_deg", a_edges, "deg");
    f.write_matrix("/charge_field/solid_fraction", nr, na, sf, "-");
    f.write_matrix("/charge_field/velocity_radial", nr, na, vr, "m/s");
    f.write_matrix("/charge_field/velocity_tangential", nr, na, vt, "m/s");
    f.set_attribute("/charge_field", "toe_angle_deg", toe);
    f.set_attribute("/charge_field", "shoulder_angle_deg", shoulder);
    f.set_attribute("/charge_field", "samples", 120.0);
  }
  f.finalize();
}

// plot_run.py turns a result file in the documented layout (one pair type
// without any collision) into non-empty power.png, spectra.png and
// charge_field.png, exit code 0.
TEST(PlotScript, WritesPngs) {
  if (!have_python_with_h5py())
    GTEST_SKIP() << "/usr/bin/python3 with h5py/matplotlib not found";
  TestWorkDir dir;
  const std::string file = dir.file("result.h5");
  write_fake_result(file, true, true);
  const std::string out = dir.file("plots");
  std::string log;
  ASSERT_EQ(run_plot(dir, file, out, &log), 0) << log;
  for (const char* png : {"power.png", "spectra.png", "charge_field.png"}) {
    const fs::path p = fs::path(out) / png;
    ASSERT_TRUE(fs::exists(p)) << png << "\n" << log;
    EXPECT_GT(fs::file_size(p), 1000u) << png;
    EXPECT_NE(log.find(p.string()), std::string::npos) << "path not printed: " << log;
  }
}

// Without /charge_field only power.png and spectra.png are written.
TEST(PlotScript, NoChargeFieldNoPolarPlot) {
  if (!have_python_with_h5py())
    GTEST_SKIP() << "/usr/bin/python3 with h5py/matplotlib not found";
  TestWorkDir dir;
  const std::string file = dir.file("result.h5");
  write_fake_result(file, false, true);
  const std::string out = dir.file("plots");
  std::string log;
  ASSERT_EQ(run_plot(dir, file, out, &log), 0) << log;
  EXPECT_GT(fs::file_size(fs::path(out) / "power.png"), 1000u);
  EXPECT_GT(fs::file_size(fs::path(out) / "spectra.png"), 1000u);
  EXPECT_FALSE(fs::exists(fs::path(out) / "charge_field.png"));
}

// A missing file, or a file without a required group (/spectra), gives exit
// code 2 and a message naming what is missing.
TEST(PlotScript, MissingInputExitsWithTwo) {
  if (!have_python_with_h5py())
    GTEST_SKIP() << "/usr/bin/python3 with h5py/matplotlib not found";
  TestWorkDir dir;
  std::string log;
  EXPECT_EQ(run_plot(dir, dir.file("nothing.h5"), dir.file("plots"), &log), 2) << log;
  EXPECT_NE(log.find("nothing.h5"), std::string::npos) << log;

  const std::string file = dir.file("result.h5");
  write_fake_result(file, false, false);
  EXPECT_EQ(run_plot(dir, file, dir.file("plots"), &log), 2) << log;
  EXPECT_NE(log.find("/spectra"), std::string::npos) << log;
}

}  // namespace
