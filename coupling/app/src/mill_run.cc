#include "tumbler/coupling/app/mill_run.h"

#include <fmt/format.h>
#include <unistd.h>
#ifdef TUMBLER_WITH_DEAL_II
#include <mpi.h>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "tumbler/coupling/analysis/charge_containment.h"
#include "tumbler/coupling/analysis/charge_field_average.h"
#include "tumbler/coupling/analysis/energy_ledger.h"
#include "tumbler/coupling/analysis/power_record.h"
#include "tumbler/coupling/analysis/wear_totals.h"
#include "tumbler/coupling/app/plot_module.h"
#include "tumbler/coupling/app/run_schedule.h"
#include "tumbler/coupling/case/case_error.h"
#include "tumbler/coupling/case/liner_mesh.h"
#include "tumbler/coupling/exchange/slurry_coupler.h"
#include "tumbler/coupling/io/checkpoint_file.h"
#include "tumbler/coupling/io/result_file.h"
#include "tumbler/coupling/io/run_frames.h"
#include "tumbler/coupling/io/run_results.h"
#include "tumbler/coupling/io/series_stream.h"
#include "tumbler/coupling/signal/lifter_passages.h"
#include "tumbler/meshes/angle_convention.h"
#include "tumbler/structure/explicit/explicit_liner.h"
#include "tumbler/structure/explicit/explicit_liner_measures.h"
#include "tumbler/structure/liner_types.h"

#ifndef TUMBLER_VERSION
#define TUMBLER_VERSION "0"
#endif

namespace tumbler::coupling::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using meshes::kPi;

/// The series go to the result file at the first power sample after this much wall time [s]:
/// often enough that a killed run loses little, seldom enough that flushing costs nothing.
constexpr double kStreamInterval = 2.0;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// A CaseError of the model as the case file's error: file, line, parameter, message.
cases::CaseInputError case_input_error(const cases::Case& c, const cases::CaseError& e) {
  const int line = cases::find_parameter_line(c.text, e.parameter());
  return cases::CaseInputError(c.source + (line ? ":" + std::to_string(line) : std::string()) +
                               ": " + e.parameter() + ": " + e.what());
}

/// The processes of the run: MPI's where deal.II's liner model brought it in, else one.
int mpi_rank_count() {
  int size = 1;
#ifdef TUMBLER_WITH_DEAL_II
  MPI_Comm_size(MPI_COMM_WORLD, &size);
#endif
  return size;
}

/// The process's resident memory [bytes] (Linux /proc/self/statm), 0 where it cannot be read.
double resident_memory_bytes() {
  std::ifstream statm("/proc/self/statm");
  double pages_total = 0, pages_resident = 0;
  if (!(statm >> pages_total >> pages_resident))
    return 0;
  return pages_resident * double(sysconf(_SC_PAGESIZE));
}

/// Progress on one terminal line: revolutions, simulated time, rate, time left.
void draw_progress(double done_fraction, double revolutions, double t, double rate, double left_s) {
  const int width = 30;
  const int filled = int(done_fraction * width);
  std::fprintf(stderr,
               "\r[%s%s] %5.1f%%  rev %5.2f  t %7.3f s  %.3g particle-steps/s  left %4.0f s ",
               std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
               100 * done_fraction, revolutions, t, rate, left_s);
  std::fflush(stderr);
}

/// What the liner is in a run: the deformable model coupled to the charge, or its contact surface
/// as a rigid wall. Built and checked before any file is written.
struct Liner {
  std::unique_ptr<exchange::LinerCoupler> coupler;  ///< null for a rigid liner
  meshes::SurfaceMesh wall;
};

/// Everything a mill run holds, phase by phase (step-44's Solid::run(): build, schedule, loop,
/// write). Build checks the case before anything is written.
class MillRun {
 public:
  MillRun(const cases::Case& c, bool progress);
  RunSummary run();
  /// Continues from the checkpoint `cp` read from `path`, written by a run of the same case.
  RunSummary resume(const io::RunCheckpoint& cp, const std::string& path);

 private:
  // build
  void build_model();
  void print_setup() const;
  void start_state();
  void open_outputs();
  io::SensorSetting sensor_setting() const {
    return {2 * c_.mill.profile.liner_radius, m_.omega * 60 / (2 * kPi), schedule_->ramp_end()};
  }
  // checkpoints
  bool checkpoints() const {
    return c_.run.checkpoint_interval > 0 || c_.run.checkpoint_wall_interval > 0;
  }
  std::string checkpoint_path() const;
  void write_checkpoint();
  template <class Archive>
  void archive(Archive& a);
  // loop
  void loop();
  void advance(long long steps, const RunSchedule::ShellSpeed& speed);
  void start_full_speed();
  void take_power_sample(long long power_steps, double omega, bool full_speed);
  void fill_slurry();
  void write_frame();
  analysis::EnergyLedger::State energy_state() const;
  // write
  RunSummary write();
  void stream_series(bool final);
  void write_results(RunSummary& s, double seconds, bool stopped);
  [[noreturn]] void stop_on_inversion(const structure::InvertedElementError& e);
  std::string balls_near(const structure::Vector3& where) const;
  void write_coupled_results(RunSummary& s, double steady_duration);
  void print_summary(const RunSummary& s, double seconds) const;

  const cases::Case& c_;
  const bool progress_;
  Liner liner_;
  cases::MillModel m_;
  charge::Backend backend_ = charge::Backend::cpu;
  std::unique_ptr<charge::ChargeSolver> solver_;
  std::unique_ptr<analysis::LinerSensors> sensors_;
  std::unique_ptr<analysis::ShellSensors> shell_sensors_;  ///< with Shell/Model = ring
  std::unique_ptr<analysis::WearTotals> wear_;
  std::unique_ptr<exchange::SlurryCoupler> slurry_;  ///< with Slurry/Model = sph
  std::optional<RunSchedule> schedule_;
  std::unique_ptr<io::ResultFile> result_;
  std::optional<io::SeriesStream> series_;
  Clock::time_point last_streamed_;
  std::unique_ptr<io::RunFrames> frames_;  ///< null when the case asks for none
  std::optional<analysis::PowerRecord> power_;
  std::optional<analysis::ChargeFieldAverage> field_;
  std::optional<analysis::ChargeFieldAverage> slurry_field_;  ///< the pulp's, with a slurry
  std::optional<analysis::EnergyLedger> ledger_;
  analysis::ChargeContainment containment_;
  double drive_work_ = 0;  ///< slice [J]
  double angle_at_ramp_end_ = 0;
  int revolution_index_ = 0;
  long long sample_ = 0;
  std::vector<double> resident_memory_;  ///< at the end of each revolution [bytes]
  bool steady_ = false;
  /// The ledger starts at the first power sample at full speed, where the drive work counted so
  /// far and the charge's state belong to the same instant (a sample's work covers its whole
  /// interval, part of it before full speed began).
  bool ledger_start_pending_ = false;
  Clock::time_point wall_start_, steady_wall_start_;
  /// Where the loop is: the charge steps taken, the next samples' and checkpoint's.
  struct LoopPosition {
    long long step = 0, next_power = 0, next_sensor = 0, next_shell = 0;
    double next_checkpoint = 0;  ///< simulated time [s]
  };
  LoopPosition at_;
  Clock::time_point last_checkpoint_;
  std::vector<io::CheckpointInputFile> input_files_;      ///< the case's files, for its checkpoints
  std::optional<io::RunFrames::Written> frames_written_;  ///< a checkpoint's, until the frames open
};

MillRun::MillRun(const cases::Case& c, bool progress) : c_(c), progress_(progress) {
  if (c.coupling.deformable && mpi_rank_count() > 1)
    throw cases::CaseInputError(
        c.source +
        ": Coupling/Liner: a coupled run uses one MPI rank (the charge is not "
        "distributed); run it without mpirun");
  try {
    if (c.run.frame_interval > 0 && !io::frames_available())
      throw cases::CaseError("Output/Frame interval",
                             "this build writes no ParaView frames (it has no VTK or deal.II); "
                             "allowed: 0");
    build_model();
  } catch (const cases::CaseError& e) {
    throw case_input_error(c, e);
  }
  backend_ = cases::chosen_backend(c.run.backend, charge::cuda_device_available());
  if (checkpoints())  // as they are now, when the model is built from them
    for (const cases::CaseInputFile& f : cases::case_input_files(c)) {
      std::ifstream in(f.path, std::ios::binary);
      if (!in)
        throw cases::CaseInputError(c.source + ": " + f.parameter + ": cannot read '" + f.path +
                                    "' for the run's checkpoints");
      input_files_.push_back(
          {f.parameter, f.path, std::vector<char>(std::istreambuf_iterator<char>(in), {})});
    }
  if (c.slurry.enabled) {
    try {
      slurry_ = std::make_unique<exchange::SlurryCoupler>(c, m_, backend_, liner_.coupler.get());
    } catch (const cases::CaseError& e) {
      throw case_input_error(c, e);
    }
  }
  schedule_.emplace(c, m_.setup.time_step, m_.omega,
                    liner_.coupler ? liner_.coupler->plan().charge_steps_per_exchange : 1,
                    bool(liner_.coupler));
  print_setup();
}

void MillRun::build_model() {
  if (c_.coupling.deformable) {
    liner_.coupler = std::make_unique<exchange::LinerCoupler>(c_);
    liner_.wall = liner_.coupler->charge_wall();
  } else {
    liner_.wall = cases::rigid_liner_wall(c_);
  }
  m_ = cases::build_mill_model(c_.mill, &liner_.wall);
  if (exchange::LinerCoupler* coupler = liner_.coupler.get()) {
    coupler->apply(coupler->plan_exchange(m_), m_);
    sensors_ = std::make_unique<analysis::LinerSensors>(c_, coupler->mesh(), coupler->measures());
    if (coupler->liner().shell())
      shell_sensors_ = std::make_unique<analysis::ShellSensors>(c_, coupler->liner());
    sensors_->check_step_at_compression(coupler->plan().structure_time_step,
                                        coupler->plan().contact_stiffness,
                                        coupler->plan().contact_damping);
    wear_ = std::make_unique<analysis::WearTotals>(
        analysis::map_surface_triangles(liner_.wall, coupler->mesh(), c_.mill.profile),
        c_.coupling.wear);
  }
  m_.setup.useful_impact_energy = c_.run.useful_impact_energy;
  m_.setup.record_vertex_impulse = bool(liner_.coupler);
  m_.setup.record_wall_wear = bool(liner_.coupler);
  m_.setup.wear_impact_speed = c_.coupling.wear.impact_speed_threshold;
  m_.setup.wear_peak_impact_angle_deg = c_.coupling.wear.peak_impact_angle_deg;
}

void MillRun::print_setup() const {
  const double dt = m_.setup.time_step;
  const double R = c_.mill.profile.liner_radius;
  const bool cuda = backend_ == charge::Backend::cuda;
  std::printf("Tumbler %s: %s\n", TUMBLER_VERSION, c_.source.c_str());
  std::printf(
      "  mill: D = %.3f m, slice %.3f m of %.3f m, %u lifters, J = %.2f, %.0f%% of critical "
      "(N_c = %.2f rpm, %.2f rpm, omega = %.3f rad/s)\n",
      2 * R, c_.mill.slice_length, c_.mill.full_length, c_.mill.profile.lifter_count,
      c_.mill.filling, 100 * c_.mill.fraction_of_critical, m_.critical_speed_rpm,
      m_.omega * 60 / (2 * kPi), m_.omega);
  std::printf("  charge: %zu particles, %.2f kg in the slice; walls: %zu triangles\n",
              m_.setup.position.size(), m_.charge_mass, m_.walls.triangle_count());
  std::printf(
      "  time step %.3e s = shortest contact time %.3e s / %.1f (impact speed %.2f m/s); "
      "stable limit %.3e s; Rayleigh step %.3e s (dt = %.2f of it)\n",
      dt, m_.shortest_contact_time, m_.shortest_contact_time / dt, m_.impact_speed,
      m_.stable_time_step, m_.rayleigh_time_step, dt / m_.rayleigh_time_step);
  std::printf("  backend %s%s, precision %s\n", cuda ? "cuda " : "cpu",
              cuda ? charge::cuda_device_name().c_str() : "", charge::precision_name);
  if (slurry_)
    std::printf(
        "  slurry: SPH pulp of %.0f kg/m^3, K = %.3g Pa s^n, n = %.2f, tau_y = %.3g Pa, filled "
        "into "
        "the settled bed's voids (x %.2f) when the shell starts to turn\n",
        c_.slurry.pulp_density, c_.slurry.viscosity, c_.slurry.flow_index, c_.slurry.yield_stress,
        c_.slurry.void_filling);
  const exchange::LinerCoupler* coupler = liner_.coupler.get();
  if (!coupler) {
    std::printf("  rigid liner: the liner mesh's contact surface, undeformed\n");
    return;
  }
  const exchange::ExchangePlan& plan = coupler->plan();
  std::printf(
      "  deformable liner: %llu hexahedra, %llu DoFs, %s; structure step %.3e s (stable %.3e s "
      "with a "
      "contact spring of %.3g N/m and dashpot of %.3g N s/m per surface vertex): %d charge step(s) "
      "per "
      "exchange\n",
      (unsigned long long)coupler->cell_count(), (unsigned long long)coupler->dof_count(),
      (c_.mill.periodic
           ? "periodic charge slice on a " +
                 std::string(structure::to_string(coupler->axial_constraint())) + " liner slice"
           : std::string("end walls on a liner of the same length"))
          .c_str(),
      plan.structure_time_step, coupler->stable_structure_time_step(), plan.contact_stiffness,
      plan.contact_damping, plan.charge_steps_per_exchange);
  std::printf("  exchange: %s\n", plan.why.c_str());
  std::printf("  liner steps on the %s (Structure/Backend = %s)\n",
              coupler->liner().backend() == execution::Backend::cuda ? "CUDA device" : "CPU",
              c_.structure.backend.c_str());
  if (coupler->added_mass() > 0)
    std::printf(
        "  selective mass scaling: %.4g kg added to the contact-surface vertices, %.2f%% of the "
        "liner's "
        "%.4g kg (Coupling/Added mass limit %.2f%%)\n",
        coupler->added_mass(), 100 * coupler->added_mass() / plan.liner_mass, plan.liner_mass,
        100 * c_.coupling.added_mass_limit);
  if (plan.charge_step_reduced())
    std::printf(
        "  the charge steps at %.3e s, the largest step the structure allows within Coupling/Added "
        "mass "
        "limit: its own step was longer; a coarser liner mesh (Liner mesh) or a larger limit would "
        "allow "
        "a longer one\n",
        dt);
}

RunSummary MillRun::run() {
  open_outputs();
  start_state();
  const RunSchedule& sch = *schedule_;
  at_ = {0, sch.power_sample_steps(), sch.sensor_sample_steps(), sch.shell_sample_steps(),
         c_.run.checkpoint_interval};
  try {
    loop();
  } catch (const structure::InvertedElementError& e) {
    stop_on_inversion(e);
  }
  return write();
}

RunSummary MillRun::resume(const io::RunCheckpoint& cp, const std::string& path) {
  start_state();
  try {
    solver_->restore_state(cp.charge);
    if (liner_.coupler) {
      if (!cp.coupler)
        throw std::invalid_argument("it holds no deformable liner, the case has one");
      liner_.coupler->restore_state(*cp.coupler);
    } else if (cp.coupler) {
      throw std::invalid_argument("it holds a deformable liner, the case has a rigid one");
    }
    if (slurry_) {
      if (!cp.slurry)
        throw std::invalid_argument("it holds no slurry, the case has one");
      slurry_->restore_state(*cp.slurry);
    } else if (cp.slurry) {
      throw std::invalid_argument("it holds a slurry, the case has none");
    }
    io::read_run_state(path, [&](io::ArchiveIn& a) { archive(a); });
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": the checkpoint does not fit its case: " + e.what());
  }
  open_outputs();  // only now: a checkpoint that does not fit leaves the earlier results alone
  if (frames_ && frames_written_)
    frames_->set_written(*frames_written_);
  std::printf("  resumed from %s at t = %.6g s\n", path.c_str(), solver_->time());
  try {
    loop();
  } catch (const structure::InvertedElementError& e) {
    stop_on_inversion(e);
  }
  return write();
}

std::string MillRun::checkpoint_path() const {
  return (fs::path(c_.run.output_directory) / "checkpoint.h5").string();
}

/// The run's state where the loop stands (between two power samples' iterations).
void MillRun::write_checkpoint() {
  io::RunCheckpoint cp;
  cp.case_source = c_.source;
  cp.case_text = c_.text;
  cp.input_files = input_files_;
  cp.charge = solver_->save_state();
  if (liner_.coupler)
    cp.coupler = liner_.coupler->save_state();
  if (slurry_)
    cp.slurry = slurry_->save_state();
  io::write_checkpoint(checkpoint_path(), cp, [&](io::ArchiveOut& a) { archive(a); });
  last_checkpoint_ = Clock::now();
}

/// A collection's frames: their times, and their file names one per line.
template <class Archive>
void archive_frame_list(Archive& a, std::vector<std::pair<double, std::string>>& frames) {
  std::vector<double> times;
  std::vector<char> names;
  for (const auto& [t, name] : frames) {
    times.push_back(t);
    names.insert(names.end(), name.begin(), name.end());
    names.push_back('\n');
  }
  a.numbers("times", times);
  a.plain("names", names);
  if constexpr (Archive::reading) {
    frames.clear();
    std::size_t from = 0;
    for (double t : times) {
      const auto end = std::find(names.begin() + std::ptrdiff_t(from), names.end(), '\n');
      if (end == names.end())
        throw std::runtime_error("checkpoint: fewer frame names than frame times");
      frames.emplace_back(t, std::string(names.begin() + std::ptrdiff_t(from), end));
      from = std::size_t(end - names.begin()) + 1;
    }
  }
}

/// Every member of the run's own state and its samplers' (the charge's and the coupler's are in
/// the checkpoint beside it).
template <class Archive>
void MillRun::archive(Archive& a) {
  a.integer("step", at_.step);
  a.integer("next_power", at_.next_power);
  a.integer("next_sensor", at_.next_sensor);
  a.integer("next_shell", at_.next_shell);
  a.number("next_checkpoint", at_.next_checkpoint);
  a.number("drive_work", drive_work_);
  a.number("angle_at_ramp_end", angle_at_ramp_end_);
  a.integer("revolution_index", revolution_index_);
  a.integer("sample", sample_);
  a.numbers("resident_memory", resident_memory_);
  a.integer("steady", steady_);
  a.integer("ledger_start_pending", ledger_start_pending_);
  if (c_.run.frame_interval > 0)
    a.group("frames", [&] {
      io::RunFrames::Written w;
      if constexpr (!Archive::reading)
        w = frames_->written();
      for (auto [name, list] : {std::pair{"particles", &w.particles},
                                {"liner", &w.liner},
                                {"surface", &w.surface},
                                {"slurry", &w.slurry}})
        a.group(name, [&] { archive_frame_list(a, *list); });
      if constexpr (Archive::reading)
        frames_written_ = w;
    });
  a.group("power", [&] { power_->archive(a); });
  a.group("field", [&] { field_->archive(a); });
  if (slurry_field_)
    a.group("slurry_field", [&] { slurry_field_->archive(a); });
  a.group("ledger", [&] { ledger_->archive(a); });
  if (exchange::LinerCoupler* coupler = liner_.coupler.get()) {
    a.group("sensors", [&] { sensors_->archive(a); });
    a.group("wear", [&] { wear_->archive(a); });
    if (shell_sensors_)
      a.group("shell_sensors", [&] { shell_sensors_->archive(a); });
    structure::ExplicitLinerMeasures& measures = coupler->measures();
    std::vector<double> von_mises = measures.cell_max_von_mises(),
                        pressure = measures.cell_max_abs_pressure();
    a.numbers("cell_max_von_mises", von_mises);
    a.numbers("cell_max_abs_pressure", pressure);
    if constexpr (Archive::reading)
      measures.set_stress_maxima(von_mises, pressure);
  }
}

/// The charge solver and the samplers, as a run starts.
void MillRun::start_state() {
  solver_ = charge::make_charge_solver(m_.setup, backend_);
  power_.emplace(c_.mill.full_length / c_.mill.slice_length);
  field_.emplace(c_.mill.profile.liner_radius, c_.mill.slice_length, c_.run.radial_bins,
                 c_.run.angular_bins);
  if (slurry_)
    slurry_field_.emplace(c_.mill.profile.liner_radius, c_.mill.slice_length, c_.run.radial_bins,
                          c_.run.angular_bins);
  ledger_.emplace(m_.setup.gravity);
  // Every sample checks that no particle has gone through the liner (charge_containment.h).
  double wall_radius = 0, largest_radius = 0;
  for (const auto& v : m_.walls.vertices)
    wall_radius = std::max(wall_radius, std::hypot(double(v[0]), double(v[1])));
  for (const charge::real r : m_.setup.radius)
    largest_radius = std::max(largest_radius, double(r));
  containment_ = analysis::charge_containment(wall_radius, largest_radius, c_.mill.periodic,
                                              c_.mill.slice_length);
}

/// The result file and the frames: only after every check passed.
void MillRun::open_outputs() {
  const fs::path dir = c_.run.output_directory;
  fs::create_directories(dir);
  result_ = std::make_unique<io::ResultFile>((dir / "result.h5").string());
  series_.emplace(*result_);
  const bool cuda = backend_ == charge::Backend::cuda;
  io::write_case(
      *result_, c_, TUMBLER_VERSION,
      {cuda ? "cuda" : "cpu", cuda ? charge::cuda_device_name() : "cpu", charge::precision_name},
      m_.setup.time_step, m_.setup.position.size(), bool(liner_.coupler));
  if (sensors_)
    io::write_sensor_setting(*result_, *sensors_, sensor_setting());
  if (c_.run.frame_interval > 0)
    frames_ = io::open_frames(dir.string());
}

/// The balls whose surface is within 40 mm of the reference centre of an inverted cell (about
/// two cells: the balls pressing on it or on the surface next to it), nearest first.
std::string MillRun::balls_near(const structure::Vector3& where) const {
  const charge::ParticleSnapshot p = solver_->snapshot();
  const double th = solver_->shell_angle(), c = std::cos(th), s = std::sin(th);
  const double omega = schedule_->shell_speed(solver_->time()).omega;
  constexpr double kNear = 0.04;
  struct Near {
    std::size_t i;
    double gap, speed;
  };
  std::vector<Near> near;
  for (std::size_t i = 0; i < p.position.size(); ++i) {
    const double x = p.position[i].x, y = p.position[i].y;
    const double xs = c * x + s * y, ys = -s * x + c * y;  // the shell frame
    double dz = double(p.position[i].z) - where[2];
    if (c_.mill.periodic)
      dz -= c_.mill.slice_length * std::round(dz / c_.mill.slice_length);
    const double gap = std::hypot(xs - where[0], ys - where[1], dz) - double(p.radius[i]);
    if (gap < kNear)
      near.push_back({i, gap,
                      std::hypot(double(p.velocity[i].x) + omega * y,
                                 double(p.velocity[i].y) - omega * x, double(p.velocity[i].z))});
  }
  std::sort(near.begin(), near.end(), [](const Near& a, const Near& b) { return a.gap < b.gap; });
  if (near.empty())
    return "no ball within 40 mm of the cell";
  std::string out = std::to_string(near.size()) + " ball(s) within 40 mm of the cell:";
  for (std::size_t k = 0; k < std::min<std::size_t>(near.size(), 5); ++k) {
    char line[160];
    std::snprintf(line, sizeof line,
                  "%s ball %zu (%.0f mm, %.2f m/s relative to the shell, its surface %.1f mm from "
                  "the cell centre)",
                  k ? ";" : "", near[k].i, 2e3 * double(p.radius[near[k].i]), near[k].speed,
                  1e3 * near[k].gap);
    out += line;
  }
  return out;
}

/// A cell inverted: everything recorded so far goes to the result file, which keeps its .partial
/// name and says in /case why it stopped; the error names the balls on the cell.
void MillRun::stop_on_inversion(const structure::InvertedElementError& e) {
  if (progress_)
    std::fprintf(stderr, "\n");
  const std::string why = std::string(e.what()) + "; " + balls_near(e.where());
  RunSummary s;
  write_results(s, seconds_since(wall_start_), true);
  io::set_run_status(*result_, "stopped: " + why);
  throw std::runtime_error(why +
                           ". Everything recorded up to t = " + std::to_string(solver_->time()) +
                           " s is kept in " + result_->partial_path());
}

void MillRun::loop() {
  const RunSchedule& sch = *schedule_;
  const long long total = sch.total_steps();
  const bool coupled = bool(liner_.coupler);
  wall_start_ = steady_wall_start_ = last_streamed_ = last_checkpoint_ = Clock::now();
  long long &step = at_.step, &next_power = at_.next_power, &next_sensor = at_.next_sensor,
            &next_shell = at_.next_shell;
  const bool shell = coupled && shell_sensors_ && next_shell > 0;
  while (step < total) {
    if (slurry_ && !slurry_->filled() && solver_->time() >= c_.mill.settling_time * (1 - 1e-9))
      fill_slurry();
    const RunSchedule::ShellSpeed speed = sch.shell_speed(solver_->time());
    const long long target =
        std::min({next_power, coupled ? next_sensor : total, shell ? next_shell : total, total});
    advance(target - step, speed);
    step = target;
    const bool full_speed = solver_->time() > sch.ramp_end();
    if (full_speed && !steady_)
      start_full_speed();
    if (coupled && step == next_sensor) {
      double covered = 0;
      const std::vector<double> impulse = liner_.coupler->take_sensor_impulse(&covered);
      sensors_->record_impulse(impulse, covered);
      sensors_->sample(solver_->time(), solver_->shell_angle());
      next_sensor += sch.sensor_sample_steps();
    }
    if (shell && step == next_shell) {
      shell_sensors_->sample(solver_->time(), solver_->shell_angle());
      next_shell += sch.shell_sample_steps();
    }
    if (step != next_power && step != total)
      continue;
    const long long power_steps = step - (next_power - sch.power_sample_steps());
    next_power += sch.power_sample_steps();
    ++sample_;
    take_power_sample(power_steps, speed.omega, full_speed);
    if (seconds_since(last_streamed_) >= kStreamInterval)
      stream_series(false);
    if (progress_) {
      const double seconds = seconds_since(wall_start_);
      const double rate =
          double(m_.setup.position.size()) * solver_->statistics().steps / std::max(seconds, 1e-9);
      const double frac = double(step) / double(total);
      draw_progress(frac, solver_->shell_angle() / (2 * kPi), solver_->time(), rate,
                    seconds / std::max(frac, 1e-9) * (1 - frac));
    }
    const double every = c_.run.checkpoint_interval, every_wall = c_.run.checkpoint_wall_interval;
    const bool due = (every > 0 && solver_->time() >= at_.next_checkpoint * (1 - 1e-12)) ||
                     (every_wall > 0 && seconds_since(last_checkpoint_) >= every_wall);
    if (due && step < total) {
      while (every > 0 && at_.next_checkpoint <= solver_->time() * (1 + 1e-12))
        at_.next_checkpoint += every;
      write_checkpoint();
    }
  }
  if (checkpoints())
    write_checkpoint();  // the run's end: a later run can start from it
  if (progress_)
    std::fprintf(stderr, "\n");
}

/// The series recorded so far, appended to the result file: what a killed run leaves in its
/// .partial file.
void MillRun::stream_series(bool final) {
  io::stream_power(*series_, *power_);
  io::stream_energy_ledger(*series_, *ledger_);
  if (sensors_)
    io::stream_liner_records(*series_, *sensors_, final);
  if (shell_sensors_)
    io::stream_shell_records(*series_, *shell_sensors_);
  series_->put("/performance/resident_memory", resident_memory_, "bytes");
  last_streamed_ = Clock::now();
}

/// `steps` charge steps at the shell speed `speed`: whole exchanges with the deformable liner
/// (the coupler sums their impulses on the surface for the sensors); with the pulp, through its
/// steps.
void MillRun::advance(long long steps, const RunSchedule::ShellSpeed& speed) {
  solver_->set_shell_omega(speed.omega);
  exchange::LinerCoupler* coupler = liner_.coupler.get();
  auto step_charge = [&](long long n) {
    if (!coupler) {
      solver_->advance(int(n));
      return;
    }
    for (long long k = 0; k < n / schedule_->quantum(); ++k)
      coupler->exchange(*solver_, speed.omega, speed.omega_dot);
  };
  if (slurry_ && slurry_->filled())
    slurry_->advance(*solver_, steps, speed.omega, step_charge);
  else
    step_charge(steps);
}

void MillRun::start_full_speed() {
  steady_ = true;
  steady_wall_start_ = Clock::now();
  // A profiler started with capture off (`ncu --profile-from-start off`) sees the turning mill
  // alone, not the settling charge (far more list builds); without a profiler, nothing.
  if (backend_ == charge::Backend::cuda)
    charge::set_cuda_profiler_capture(true);
  angle_at_ramp_end_ = solver_->shell_angle();
  ledger_start_pending_ = true;
  if (liner_.coupler) {
    solver_->take_wall_wear();  // wear is counted at full speed only
    wear_->restart();
    sensors_->start_steady_state(angle_at_ramp_end_);
    if (shell_sensors_)
      shell_sensors_->start_steady_state(angle_at_ramp_end_);
  }
}

void MillRun::take_power_sample(long long power_steps, double omega, bool full_speed) {
  const double dt = m_.setup.time_step;
  const double T = solver_->take_mean_wall_torque();
  // The pulp's torque on the walls joins the charge's in the drive's power; the energy ledger
  // covers the charge alone (with the pulp, its residual holds the pulp's work on the balls).
  const double T_slurry = slurry_ ? slurry_->take_mean_torque(solver_->time(), omega) : 0.0;
  const double P =
      power_->add(solver_->time(), solver_->shell_angle() / (2 * kPi), T + T_slurry, omega);
  drive_work_ += -T * omega * power_steps * dt;  // the charge's share of the drive's power
  const charge::ParticleSnapshot now = solver_->snapshot();
  // The pulp's particles copied back once for the field and the frame of this sample.
  std::optional<charge::SphSnapshot> pulp;
  auto pulp_now = [&]() -> const charge::SphSnapshot& {
    if (!pulp)
      pulp = slurry_->fluid()->snapshot();
    return *pulp;
  };
  if (const long long lost = analysis::first_particle_outside(now, containment_); lost >= 0)
    throw std::runtime_error(
        analysis::lost_particle_message(now, lost, containment_, solver_->time()));
  if (full_speed && ledger_start_pending_) {
    ledger_->start(energy_state());
    ledger_start_pending_ = false;
  }
  if (full_speed) {
    power_->add_to_revolution(P, power_steps, dt);
    const int rev = int((solver_->shell_angle() - angle_at_ramp_end_) / (2 * kPi));
    if (rev > revolution_index_) {
      power_->close_revolution();
      revolution_index_ = rev;
      ledger_->close_revolution(energy_state());
      resident_memory_.push_back(resident_memory_bytes());
    }
    if (schedule_->field_sample(sample_)) {
      field_->add(now);
      if (slurry_ && slurry_->filled())
        slurry_field_->add(pulp_now().position, pulp_now().velocity, slurry_->particle_volume());
    }
  }
  if (frames_ && schedule_->frame_sample(sample_)) {
    frames_->write_particles(solver_->time(), now);
    if (slurry_ && slurry_->filled())
      frames_->write_slurry(solver_->time(), pulp_now(), c_.slurry.particle_spacing);
    write_frame();
  }
}

void MillRun::write_frame() {
  if (exchange::LinerCoupler* coupler = liner_.coupler.get()) {
    wear_->add(solver_->take_wall_wear());
    frames_->write_deformable_liner(solver_->time(), *coupler, liner_.wall, *wear_);
  } else {
    frames_->write_rigid_liner(solver_->time(), m_.walls, solver_->shell_angle());
  }
}

/// The pulp filled into the settled charge, when the shell starts to turn.
void MillRun::fill_slurry() {
  try {
    slurry_->fill(*solver_);
  } catch (const cases::CaseError& e) {
    throw case_input_error(c_, e);
  }
  if (progress_)
    std::fprintf(stderr, "\n");
  std::printf("  %s\n", slurry_->description().c_str());
}

analysis::EnergyLedger::State MillRun::energy_state() const {
  analysis::EnergyLedger::State e = ledger_->charge_state(*solver_);
  e.drive_work = drive_work_;
  if (liner_.coupler) {
    const exchange::LinerEnergy l = liner_.coupler->energy();
    e.liner_stored = l.stored;
    e.liner_work = l.charge_work;
    e.rubber_dissipation = l.rubber_dissipation;
    e.liner_body_work = l.body_force_work;
  }
  return e;
}

RunSummary MillRun::write() {
  const double seconds = seconds_since(wall_start_);
  RunSummary s;
  write_results(s, seconds, false);
  io::set_run_status(*result_, io::kRunComplete);
  s.result_file = result_->finalize();
  print_summary(s, seconds);
  if (c_.run.plots)
    run_plot_module(s.result_file, c_.run.output_directory);
  return s;
}

/// Every result into the file, unfinalized. A stopped run's liner may be inverted: its energies
/// cannot be evaluated, so its last partial revolution is not closed.
void MillRun::write_results(RunSummary& s, double seconds, bool stopped) {
  s.particles = (long long)m_.setup.position.size();
  s.particle_steps_per_second =
      double(s.particles) * solver_->statistics().steps / std::max(seconds, 1e-9);
  if (!stopped && power_->revolution_time() > 0.5 * 2 * kPi / std::max(m_.omega, 1e-12)) {
    power_->close_revolution();
    ledger_->close_revolution(energy_state());  // the last, partial revolution
    resident_memory_.push_back(resident_memory_bytes());
  }
  s.mean_power_full_length_W =
      power_->mean_full_length_power(schedule_->ramp_end(), angle_at_ramp_end_);
  stream_series(true);
  io::ResultFile& result = *result_;
  io::write_power(result, s.mean_power_full_length_W, c_.mill);
  io::write_spectra(result, solver_->spectrum(), m_.material_names);

  // Averaged charge field and toe/shoulder in the band just inside the lifter tips.
  double d_mean = 0;
  for (const auto& k : c_.mill.classes)
    d_mean += k.mass_fraction * k.diameter;
  const double tip = c_.mill.profile.liner_radius - c_.mill.profile.lifter_height;
  const analysis::ChargeFieldAverage::ToeShoulder ts =
      field_->toe_and_shoulder(tip - 3 * d_mean, tip);
  s.toe_deg = ts.toe_deg;
  s.shoulder_deg = ts.shoulder_deg;
  s.toe_found = ts.found && field_->samples() > 0;
  io::write_charge_field(result, *field_, ts);
  if (slurry_) {
    const analysis::ChargeFieldAverage::ToeShoulder pulp_ts =
        slurry_field_->toe_and_shoulder(tip - 3 * d_mean, tip);
    s.slurry_toe_found = pulp_ts.found && slurry_field_->samples() > 0;
    s.slurry_toe_deg = pulp_ts.toe_deg;
    s.slurry_shoulder_deg = pulp_ts.shoulder_deg;
    s.slurry_distribution =
        analysis::slurry_distribution(*field_, *slurry_field_, 1 - c_.mill.bed_porosity);
    for (double v : slurry_->record().max_speed)
      s.slurry_mach = std::max(s.slurry_mach, v / slurry_->fluid()->time_step().sound_speed);
    io::write_slurry_field(result, *slurry_field_, pulp_ts, s.slurry_distribution);
  }
  result.set_attribute("/performance", "particle_steps_per_s", s.particle_steps_per_second);
  result.set_attribute("/performance", "wall_seconds", seconds);
  result.set_attribute("/performance", "steady_wall_seconds",
                       steady_ ? seconds_since(steady_wall_start_) : 0.0);
  const charge::ChargeStatistics counts = solver_->statistics();
  result.set_attribute("/performance", "list_builds", double(counts.list_builds));
  result.set_attribute("/performance", "wall_bin_builds", double(counts.wall_bin_builds));
  result.set_attribute("/performance", "wall_bin_build_seconds", counts.wall_bin_build_seconds);
  io::write_energy_ledger(result, *ledger_);
  if (slurry_)
    io::write_slurry(result, *slurry_);
  if (liner_.coupler)
    write_coupled_results(s, steady_ ? solver_->time() - schedule_->ramp_end() : 0.0);
  for (const analysis::EnergyLedger::Revolution& r : ledger_->revolutions())
    s.energy_relative_residual.push_back(r.relative_residual);
  s.revolution_power_W = power_->revolution_mean();
  s.resident_memory_bytes = resident_memory_;
  if (frames_)
    frames_->write_collections();
}

void MillRun::write_coupled_results(RunSummary& s, double steady_duration) {
  const exchange::LinerCoupler& coupler = *liner_.coupler;
  wear_->add(solver_->take_wall_wear());
  const double scale = c_.mill.full_length / c_.mill.slice_length;
  io::write_sensors(*result_, *sensors_, scale, sensor_setting());
  io::write_liner_stress(*result_, *sensors_);
  if (shell_sensors_)
    io::write_shell(*result_, *shell_sensors_, *coupler.liner().shell(), c_.structure);
  io::write_wear(*result_, *wear_, steady_duration);
  io::write_exchange(*result_, coupler, c_.mill.periodic);
  for (const analysis::LifterRecord& r : sensors_->lifters()) {
    const analysis::LifterSignature sig = sensors_->signature(r);
    const analysis::SignatureFeatures& f = sig.features;
    if (f.found)
      std::printf(
          "  lifter %u signature (revolutions from %d, %d used): toe %.1f deg, shoulder %.1f deg, "
          "largest "
          "peak %.1f deg (%.3f mm), peak spacing %.1f deg\n",
          r.lifter, sig.first_revolution, sig.deflection.revolutions_used, f.toe_deg,
          f.shoulder_deg, f.largest_peak_deg, 1e3 * f.largest_peak_height, f.peak_spacing_deg);
    else
      std::printf("  lifter %u signature: no features (%s)\n", r.lifter, f.message.c_str());
  }
  // Every passage of every sensor lifter: the features' spread over passages.
  const signal::RecordFeatures all =
      signal::lifter_passage_features(*sensors_, schedule_->ramp_end());
  signal::write_passage_features(*result_, all, sensors_->lifters().size());
  auto spread = [](const signal::FeatureSpread& x) {
    return x.count > 1    ? fmt::format("{:.1f} +- {:.1f} ({})", x.mean, x.spread, x.count)
           : x.count == 1 ? fmt::format("{:.1f} (1)", x.mean)
                          : std::string("-");
  };
  if (all.passages > 0)
    std::printf(
        "  signature over %d passages of %zu lifters (mean; mean +- spread over the passages "
        "where found): toe %.1f; %s deg, shoulder %.1f; %s deg, largest peak %.1f; %s deg, peak "
        "spacing %.1f; %s deg\n",
        all.passages, sensors_->lifters().size(), all.of_mean.toe_deg, spread(all.toe).c_str(),
        all.of_mean.shoulder_deg, spread(all.shoulder).c_str(), all.of_mean.largest_peak_deg,
        spread(all.largest_peak).c_str(), all.of_mean.peak_spacing_deg,
        spread(all.peak_spacing).c_str());
  s.passage_features = all;
  const exchange::CouplingTimers tm = coupler.timers();
  s.timers = tm;
  s.coupled = true;
  s.charge_steps_per_exchange = coupler.plan().charge_steps_per_exchange;
  s.structure_time_step = coupler.plan().structure_time_step;
  s.signature = sensors_->signature_summary();
  std::printf("  contact-steps with a ball's centre behind a liner face, at full speed: %.0f\n",
              wear_->behind_face_contact_steps());
  const structure::StressSummary& least = sensors_->least_volume_ratio();
  s.least_volume_ratio = least.smallest_volume_ratio;
  if (!sensors_->smallest_volume_ratio().empty())
    std::printf(
        "  rubber nearest to inverting: det F = %.3f at t = %.3f s in the cell centred at (%.3f, "
        "%.3f, %.3f) m\n",
        least.smallest_volume_ratio, sensors_->least_volume_ratio_time(),
        least.smallest_volume_ratio_at[0], least.smallest_volume_ratio_at[1],
        least.smallest_volume_ratio_at[2]);
  s.least_volume_ratio_step_ratio = sensors_->least_volume_ratio_step_ratio();
  if (s.least_volume_ratio_step_ratio > 0) {
    const structure::StepMargin& mg = sensors_->least_volume_ratio_step_margin();
    std::printf(
        "  the structure's step at the most compressed state checked (det F = %.3f): %.2f of its "
        "critical step (%.3e s, limited at the node (%.3f, %.3f, %.3f) m; cells up to %.2f times "
        "stiffer than undeformed)\n",
        sensors_->checked_volume_ratio(), s.least_volume_ratio_step_ratio, mg.critical_time_step,
        mg.critical_node[0], mg.critical_node[1], mg.critical_node[2], mg.largest_stiffening);
  }
  std::printf("  wall time: charge %.1f s, structure %.1f s, exchange %.1f s (%.1f%%)\n", tm.charge,
              tm.structure, tm.exchange,
              100 * tm.exchange / std::max(tm.charge + tm.structure + tm.exchange, 1e-12));
}

void MillRun::print_summary(const RunSummary& s, double seconds) const {
  const double scale = c_.mill.full_length / c_.mill.slice_length;
  std::printf("  mean net power, full length: %.2f kW (slice %.3f kW)\n",
              s.mean_power_full_length_W / 1e3, s.mean_power_full_length_W / scale / 1e3);
  if (s.toe_found)
    std::printf(
        "  toe %.1f deg, shoulder %.1f deg (sensor convention: 0 at 9 o'clock, growing with "
        "rotation)\n",
        s.toe_deg, s.shoulder_deg);
  if (slurry_ && slurry_->filled() && !slurry_->record().power.empty()) {
    const auto& p = slurry_->record().power;
    const std::size_t from = p.size() / 2;  // the second half of the samples after the fill
    double mean = 0;
    for (std::size_t k = from; k < p.size(); ++k)
      mean += p[k];
    mean /= double(p.size() - from);
    const double c0 = slurry_->fluid()->time_step().sound_speed;
    std::printf(
        "  slurry: %.3f kW of the slice's power (the second half of its samples); its largest "
        "speed %.2f m/s, Mach %.2f\n",
        mean / 1e3, s.slurry_mach * c0, s.slurry_mach);
    if (s.slurry_mach > 0.1)
      std::printf(
          "  slurry: Mach %.2f is above 0.1: the pulp's density moved by up to about %.0f%% "
          "(M^2), beyond weak compressibility's 1%%; Slurry/Sound speed %.0f m/s or more keeps "
          "it within\n",
          s.slurry_mach, 100 * s.slurry_mach * s.slurry_mach, 10 * s.slurry_mach * c0);
    if (s.slurry_toe_found)
      std::printf("  slurry: toe %.1f deg, shoulder %.1f deg (in the charge's band)\n",
                  s.slurry_toe_deg, s.slurry_shoulder_deg);
    const analysis::SlurryDistribution& d = s.slurry_distribution;
    if (d.found)
      std::printf(
          "  slurry: %.0f%% of the pulp in the charge's bed (its voids %.0f%% full), %.0f%% in "
          "its dilute part, %.0f%% beyond it (the pool)\n",
          100 * d.bed_share, 100 * d.bed_saturation, 100 * d.dilute_share, 100 * d.pool_share);
  }
  std::printf("  %.3g particle-steps/s over %.1f s wall time\n", s.particle_steps_per_second,
              seconds);
  std::printf("  wrote %s\n", s.result_file.c_str());
}

}  // namespace

RunSummary run_mill(const cases::Case& c, bool progress) {
  return MillRun(c, progress).run();
}

RunSummary resume_mill(const std::string& checkpoint, bool progress) {
  const io::RunCheckpoint cp = io::read_checkpoint(checkpoint);
  // The files the case names come from the checkpoint's copies, written beside it: the model is
  // rebuilt from what the run was built from, on any machine, whatever became of the originals.
  std::string text = cp.case_text;
  const fs::path inputs = fs::absolute(fs::path(checkpoint)).parent_path() / "checkpoint_inputs";
  for (std::size_t k = 0; k < cp.input_files.size(); ++k) {
    const io::CheckpointInputFile& f = cp.input_files[k];
    fs::create_directories(inputs);
    const fs::path copy = inputs / (std::to_string(k) + "_" + fs::path(f.path).filename().string());
    std::ofstream out(copy, std::ios::binary);
    out.write(f.bytes.data(), std::streamsize(f.bytes.size()));
    if (!out.flush())
      throw std::runtime_error(checkpoint + ": cannot write its copy of " + f.parameter + " to " +
                               copy.string());
    std::printf("  %s: '%s' from the checkpoint's copy, %s\n", f.parameter.c_str(), f.path.c_str(),
                copy.string().c_str());
    text = cases::with_parameter(text, f.parameter, copy.string());
  }
  const cases::Case c = cases::parse_case_text(text, cp.case_source);
  return MillRun(c, progress).resume(cp, checkpoint);
}

}  // namespace tumbler::coupling::app
