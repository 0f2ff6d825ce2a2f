// `tumbler liner`: the rubber liner alone under a load case, static (Newton, load increments) or
// dynamic (explicit central differences from rest), with the sensor lifter's signals, VTU frames
// and an HDF5 time series.

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tumbler/coupling/app/liner_commands.h"
#include "tumbler/coupling/case/case_error.h"
#include "tumbler/coupling/case/liner_mesh.h"
#include "tumbler/coupling/case/mill_case.h"
#include "tumbler/coupling/io/result_file.h"
#include "tumbler/meshes/angle_convention.h"
#include "tumbler/structure/surface_load.h"

namespace tumbler::coupling::app {
namespace {

using cases::Case;
using cases::critical_speed_rpm;
using cases::LinerLoadCase;
using cases::LinerStructureCase;
using io::ResultFile;
using meshes::kPi;
using structure::Vector3;

bool on_face(const meshes::BoundaryFace& f, const LinerLoadCase& l) {
  using meshes::SurfacePart;
  if (f.lifter != static_cast<int>(l.lifter))
    return false;
  const auto p = static_cast<SurfacePart>(f.part);
  switch (l.face) {
    case LinerLoadCase::Face::leading:
      return p == SurfacePart::leading_side || p == SurfacePart::leading_chamfer;
    case LinerLoadCase::Face::trailing:
      return p == SurfacePart::trailing_side || p == SurfacePart::trailing_chamfer;
    case LinerLoadCase::Face::top:
      return p == SurfacePart::top;
  }
  return false;
}

/// Nodal forces of the load case at full magnitude (3 per contact-surface vertex).
std::vector<double> load_forces(const Case& c,
                                const meshes::HexMesh& mesh,
                                const structure::ContactSurface& s) {
  const LinerLoadCase& l = c.structure.load;
  const meshes::LinerProfile& p = c.mill.profile;
  if (p.lifter_count == 0)
    throw std::invalid_argument(
        "Liner load/Lifter: the liner has no lifters to load (Liner/Lifter count = 0)");
  bool parts_known = false;
  for (const auto& f : mesh.faces)
    parts_known = parts_known || f.part >= 0;
  if (!parts_known)
    throw std::invalid_argument(
        "Liner load/Face: this mesh names no lifter faces (a .msh gives only the "
        "contact surface); load cases need the mesh generated from the Liner profile");
  if (l.kind == LinerLoadCase::Kind::pressure) {
    // A pressure pushes into the rubber: traction -p n with n the outward normal.
    const double pr = l.magnitude;
    return structure::traction_forces(
        mesh, s, [&](const meshes::BoundaryFace& f) { return on_face(f, l); },
        [pr](const Vector3&, const Vector3& n) {
          return Vector3{-pr * n[0], -pr * n[1], -pr * n[2]};
        });
  }
  // A line load on the top edge of the chosen side, toward the lifter's centre line (for the
  // leading side: against the rotation, as the charge pushes it).
  const double phi = meshes::lifter_centre_math_angle_rad(p, l.lifter);
  const Vector3 er{std::cos(phi), std::sin(phi), 0}, et{-std::sin(phi), std::cos(phi), 0};
  const double side = l.face == LinerLoadCase::Face::leading ? 1.0 : -1.0;
  const double u = side * 0.5 * p.lifter_top_width, radial = p.liner_radius - p.lifter_height;
  const double tol = 1e-6 + 1e-3 * c.structure.mesh.profile_element_size;
  std::map<double, std::size_t> by_z;
  for (std::size_t i = 0; i < s.vertex_count(); ++i) {
    const Vector3& x = s.reference_position[i];
    const double dx = x[0] - (radial * er[0] + u * et[0]), dy = x[1] - (radial * er[1] + u * et[1]);
    if (std::hypot(dx, dy) < tol)
      by_z[x[2]] = i;
  }
  if (by_z.size() < 2)
    throw std::invalid_argument(
        "Liner load/Load: a line load needs a mesh edge along the top corner of lifter " +
        std::to_string(l.lifter) +
        "; with a Liner/Lifter corner radius there is none (use a pressure)");
  std::vector<double> forces(3 * s.vertex_count(), 0.0);
  std::vector<std::pair<double, std::size_t>> nodes(by_z.begin(), by_z.end());
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const double lo = k == 0 ? nodes[k].first : 0.5 * (nodes[k - 1].first + nodes[k].first);
    const double hi =
        k + 1 == nodes.size() ? nodes[k].first : 0.5 * (nodes[k].first + nodes[k + 1].first);
    const double fk = l.magnitude * (hi - lo);
    for (int d = 0; d < 3; ++d)
      forces[3 * nodes[k].second + d] = -side * fk * et[d];
  }
  return forces;
}

std::vector<double> scaled(const std::vector<double>& f, double s) {
  std::vector<double> out(f);
  for (double& x : out)
    x *= s;
  return out;
}

/// The time series `tumbler liner` records of its sensor lifter and the whole liner.
struct LinerSeries {
  std::vector<double> time, deflection, section_t, section_r, von_mises, reaction_x, reaction_y,
      reaction_z, kinetic, strain, energy_time;
};

const char* face_name(LinerLoadCase::Face f) {
  return f == LinerLoadCase::Face::leading    ? "leading"
         : f == LinerLoadCase::Face::trailing ? "trailing"
                                              : "top";
}

/// `tumbler liner` in phases: build (mesh, model, sensor, load, frame) -> open the result ->
/// solve (static load increments, or explicit dynamics from rest) -> write.
class LinerRun {
 public:
  LinerRun(const Case& c, bool print);
  LinerRunSummary run();

 private:
  void print_setup() const;
  void open_result();
  void solve_static();
  void solve_dynamic();
  void sample(double time);
  void write_frame(double time);
  void write_result();
  void print_summary() const;

  const Case& c_;
  const LinerStructureCase& sc_;
  const LinerLoadCase& l_;
  const bool root_;
  const bool print_;
  const meshes::HexMesh mesh_;
  structure::LinerModel model_;
  unsigned sensor_ = 0;
  std::vector<double> full_load_;
  Vector3 applied_{};
  structure::FrameState frame_;
  double omega_ = 0;
  std::string dir_, frames_dir_;
  std::unique_ptr<ResultFile> h5_;
  std::vector<std::pair<double, std::string>> pvd_;
  LinerSeries series_;
  LinerRunSummary sum_;
};

/// The ring shell is the explicit liner's (a coupled run); this command's deal.II model holds the
/// bolted face rigid.
const Case& rigid_shell_case(const Case& c) {
  if (c.structure.options.shell.model != structure::ShellModel::rigid)
    throw cases::CaseError("Shell/Model",
                           "ring is stepped by the explicit liner of a coupled run (tumbler run "
                           "with Coupling/Liner = deformable); tumbler liner holds the bolted face "
                           "rigid: set Shell/Model = rigid");
  return c;
}

LinerRun::LinerRun(const Case& c, bool print)
    : c_(rigid_shell_case(c)),
      sc_(c.structure),
      l_(c.structure.load),
      root_(dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0),
      print_(print && root_),
      mesh_(cases::build_liner_mesh(c)),
      model_(mesh_, sc_.materials, sc_.options, MPI_COMM_WORLD) {
  const meshes::LinerProfile& p = c.mill.profile;
  const double z_mid = 0.5 * (sc_.mesh.z0 + sc_.mesh.z1);
  sensor_ = model_.add_lifter_sensor(
      structure::lifter_sensor_definition(p, sc_.sensor_lifter, z_mid, sc_.section_depth));
  full_load_ = load_forces(c, mesh_, model_.contact_surface());

  // The frame: the loaded lifter at the chosen sensor angle at t = 0; the Mill's speed if turning.
  const double lifter_sensor_angle = meshes::lifter_centre_sensor_angle_deg(p, l_.lifter);
  frame_.angle = (l_.frame_angle_deg - lifter_sensor_angle) * kPi / 180.0;
  double largest_ball = 0;
  for (const auto& k : c.mill.classes)
    largest_ball = std::max(largest_ball, k.diameter);
  omega_ = l_.rotation ? c.mill.fraction_of_critical *
                             critical_speed_rpm(2 * p.liner_radius, largest_ball) * 2 * kPi / 60.0
                       : 0.0;
  frame_.omega = omega_;
  frame_.gravity = l_.gravity ? Vector3{0, -9.81, 0} : Vector3{0, 0, 0};
  model_.set_frame(frame_);

  sum_.dofs = model_.dof_count();
  sum_.cells = model_.cell_count();
  sum_.critical_time_step = model_.critical_time_step();
  applied_ = structure::total_force(full_load_);
  for (int d = 0; d < 3; ++d)
    sum_.applied_force[d] = applied_[d];
  dir_ = c.run.output_directory;
  frames_dir_ = dir_ + "/liner_frames";
}

void LinerRun::print_setup() const {
  if (!print_)
    return;
  std::printf(
      "tumbler liner: %llu hexahedra, %llu DoFs on %u rank(s); %s, %s of %g %s on the %s face of "
      "lifter %u; sensor lifter %u\n",
      sum_.cells, sum_.dofs, model_.rank_count(),
      l_.analysis == LinerLoadCase::Analysis::dynamic ? "explicit dynamics" : "static Newton",
      l_.kind == LinerLoadCase::Kind::pressure ? "pressure" : "line load", l_.magnitude,
      l_.kind == LinerLoadCase::Kind::pressure ? "Pa" : "N/m", face_name(l_.face), l_.lifter,
      sc_.sensor_lifter);
}

void LinerRun::open_result() {
  if (root_)
    std::filesystem::create_directories(frames_dir_);
  MPI_Barrier(MPI_COMM_WORLD);
  if (!root_)
    return;
  h5_ = std::make_unique<ResultFile>(dir_ + "/liner.h5");
  h5_->write_text("/case/text", c_.text);
  h5_->write_text("/case/source", c_.source);
  h5_->set_attribute("/liner", "dofs", double(sum_.dofs));
  h5_->set_attribute("/liner", "cells", double(sum_.cells));
  h5_->set_attribute("/liner", "critical_time_step", sum_.critical_time_step);
  h5_->set_attribute("/liner", "analysis",
                     l_.analysis == LinerLoadCase::Analysis::dynamic ? "dynamic" : "static");
}

void LinerRun::sample(double time) {
  const auto r = model_.read_lifter_sensor(sensor_);
  const auto s = model_.stress_summary();
  const auto e = model_.energies();
  const Vector3 reaction = model_.bolted_face_reaction();
  LinerSeries& q = series_;
  q.time.push_back(time);
  q.deflection.push_back(r.deflection);
  q.section_t.push_back(r.section_tangential);
  q.section_r.push_back(r.section_radial);
  q.von_mises.push_back(s.max_von_mises);
  q.reaction_x.push_back(reaction[0]);
  q.reaction_y.push_back(reaction[1]);
  q.reaction_z.push_back(reaction[2]);
  q.kinetic.push_back(e.kinetic);
  q.strain.push_back(e.strain);
  // energies() belongs to the last completed integer step, a step before the state's time.
  q.energy_time.push_back(model_.step_count() > 0 ? time - model_.time_step() : time);
  sum_.peak_von_mises = std::max(sum_.peak_von_mises, s.max_von_mises);
  if (std::abs(r.deflection) > std::abs(sum_.peak_tip_deflection))
    sum_.peak_tip_deflection = r.deflection;
}

void LinerRun::write_frame(double time) {
  pvd_.emplace_back(
      time, "liner_frames/" + model_.write_vtu(frames_dir_, "liner", unsigned(pvd_.size())));
}

void LinerRun::solve_static() {
  write_frame(0.0);
  for (unsigned k = 1; k <= l_.load_steps; ++k) {
    model_.set_surface_forces(scaled(full_load_, double(k) / l_.load_steps));
    const auto rep = model_.solve_static();
    if (print_)
      std::printf("  load %3.0f%%: %u Newton iterations, residual %.3e -> %.3e N\n",
                  100.0 * k / l_.load_steps, rep.iterations, rep.initial_residual,
                  rep.final_residual);
    sample(double(k) / l_.load_steps);
  }
  write_frame(1.0);
}

void LinerRun::solve_dynamic() {
  // Start from equilibrium under the frame's loads (gravity, centrifugal), so that only the load
  // case sets the liner moving, not a sudden gravity.
  if (l_.gravity || l_.rotation) {
    const auto rep = model_.solve_static();
    if (print_)
      std::printf("  initial equilibrium under the frame's body forces: %u Newton iterations\n",
                  rep.iterations);
  }
  const double dt = sc_.options.time_step_safety * sum_.critical_time_step;
  model_.set_time_step(dt);
  sum_.time_step = dt;
  const auto n_steps = static_cast<unsigned long long>(std::ceil(l_.duration / dt));
  if (print_)
    std::printf("  time step %.3e s (%.2f x the critical %.3e s), %llu steps\n", dt,
                sc_.options.time_step_safety, sum_.critical_time_step, n_steps);
  double next_sample = 0, next_frame = 0;
  for (unsigned long long s = 0; s <= n_steps; ++s) {
    const double t = model_.time();
    if (t + 1e-12 * dt >= next_sample) {
      sample(t);
      next_sample += l_.sample_interval;
    }
    if (l_.frame_interval > 0 && t + 1e-12 * dt >= next_frame) {
      write_frame(t);
      next_frame += l_.frame_interval;
    }
    if (s == n_steps)
      break;
    const double ramp = l_.ramp_time > 0 ? std::min(1.0, t / l_.ramp_time) : 1.0;
    model_.set_surface_forces(scaled(full_load_, ramp));
    structure::FrameState f = frame_;
    f.angle = frame_.angle + omega_ * t;
    model_.set_frame(f);
    model_.step();
  }
  if (l_.frame_interval <= 0)
    write_frame(model_.time());
  sum_.steps = model_.step_count();
}

void LinerRun::write_result() {
  const auto r = model_.read_lifter_sensor(sensor_);
  const auto st = model_.stress_summary();
  const Vector3 reaction = model_.bolted_face_reaction();
  sum_.tip_deflection = r.deflection;
  sum_.section_tangential = r.section_tangential;
  sum_.section_radial = r.section_radial;
  sum_.max_von_mises = st.max_von_mises;
  sum_.max_von_mises_at = st.max_von_mises_at;
  for (int d = 0; d < 3; ++d)
    sum_.bolted_reaction[d] = reaction[d];
  structure::write_pvd(dir_ + "/liner.pvd", pvd_, MPI_COMM_WORLD);
  if (!root_)
    return;
  const LinerSeries& q = series_;
  const char* time_unit = l_.analysis == LinerLoadCase::Analysis::dynamic ? "s" : "load fraction";
  const std::string g = "/liner/";
  h5_->write_vector(g + "time", q.time, time_unit);
  h5_->write_vector(g + "tip_deflection", q.deflection, "m");
  h5_->write_vector(g + "section_force_tangential", q.section_t, "N");
  h5_->write_vector(g + "section_force_radial", q.section_r, "N");
  h5_->write_vector(g + "max_von_mises", q.von_mises, "Pa");
  h5_->write_vector(g + "bolted_reaction_x", q.reaction_x, "N");
  h5_->write_vector(g + "bolted_reaction_y", q.reaction_y, "N");
  h5_->write_vector(g + "bolted_reaction_z", q.reaction_z, "N");
  h5_->write_vector(g + "energy_time", q.energy_time, time_unit);
  h5_->write_vector(g + "kinetic_energy", q.kinetic, "J");
  h5_->write_vector(g + "strain_energy", q.strain, "J");
  h5_->set_attribute("/liner", "applied_force_x", applied_[0]);
  h5_->set_attribute("/liner", "applied_force_y", applied_[1]);
  h5_->set_attribute("/liner", "time_step", sum_.time_step);
  sum_.result_file = h5_->finalize();
}

void LinerRun::print_summary() const {
  if (!print_)
    return;
  const double* reaction = sum_.bolted_reaction;
  std::printf(
      "  sensor lifter %u: tip deflection %.4f mm (tangential, + along the rotation), peak %.4f "
      "mm\n",
      sc_.sensor_lifter, 1e3 * sum_.tip_deflection, 1e3 * sum_.peak_tip_deflection);
  std::printf("  section force behind it: tangential %.2f N, radial %.2f N\n",
              sum_.section_tangential, sum_.section_radial);
  std::printf(
      "  peak von Mises stress %.4f MPa at (%.4f, %.4f, %.4f) m; largest over the run %.4f MPa\n",
      1e-6 * sum_.max_von_mises, sum_.max_von_mises_at[0], sum_.max_von_mises_at[1],
      sum_.max_von_mises_at[2], 1e-6 * sum_.peak_von_mises);
  std::printf(
      "  applied load (%.2f, %.2f, %.2f) N; bolted-face reaction (%.2f, %.2f, %.2f) N (shell "
      "frame)\n",
      applied_[0], applied_[1], applied_[2], reaction[0], reaction[1], reaction[2]);
  std::printf("  wrote %s, %s/liner.pvd and %zu VTU frame(s)\n", sum_.result_file.c_str(),
              dir_.c_str(), pvd_.size());
}

LinerRunSummary LinerRun::run() {
  print_setup();
  open_result();
  if (l_.analysis == LinerLoadCase::Analysis::static_solve)
    solve_static();
  else
    solve_dynamic();
  write_result();
  print_summary();
  return sum_;
}

}  // namespace

LinerRunSummary run_liner(const Case& c, bool print) {
  return LinerRun(c, print).run();
}

}  // namespace tumbler::coupling::app
