// `tumbler liner`: the rubber liner alone under a load case, static (Newton, load increments) or
// dynamic (explicit central differences from rest), with the sensor lifter's signals, VTU frames
// and an HDF5 time series.

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "tumbler/coupling/liner_commands.h"
#include "tumbler/coupling/mill_case.h"
#include "tumbler/coupling/result_file.h"
#include "tumbler/meshes/profile_outline.h"
#include "tumbler/structure/surface_load.h"

namespace tumbler::coupling {
namespace {

using structure::Vector3;
constexpr double kPi = 3.14159265358979323846;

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
std::vector<double> load_forces(const Case& c, const meshes::HexMesh& mesh, const structure::ContactSurface& s) {
  const LinerLoadCase& l = c.structure.load;
  const meshes::LinerProfile& p = c.mill.profile;
  if (p.lifter_count == 0)
    throw std::invalid_argument("Liner load/Lifter: the liner has no lifters to load (Liner/Lifter count = 0)");
  bool parts_known = false;
  for (const auto& f : mesh.faces)
    parts_known = parts_known || f.part >= 0;
  if (!parts_known)
    throw std::invalid_argument("Liner load/Face: this mesh names no lifter faces (a .msh gives only the "
                                "contact surface); load cases need the mesh generated from the Liner profile");
  if (l.kind == LinerLoadCase::Kind::pressure) {
    // A pressure pushes into the rubber: traction -p n with n the outward normal.
    const double pr = l.magnitude;
    return structure::traction_forces(mesh, s, [&](const meshes::BoundaryFace& f) { return on_face(f, l); },
                                      [pr](const Vector3&, const Vector3& n) {
                                        return Vector3{-pr * n[0], -pr * n[1], -pr * n[2]};
                                      });
  }
  // A line load on the top edge of the chosen side, toward the lifter's centre line (for the
  // leading side: against the rotation, as the charge pushes it).
  const double phi = (180.0 + p.first_lifter_angle_deg + 360.0 * l.lifter / p.lifter_count) * kPi / 180.0;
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
    throw std::invalid_argument("Liner load/Load: a line load needs a mesh edge along the top corner of lifter " +
                                std::to_string(l.lifter) + "; with a Liner/Lifter corner radius there is none (use a pressure)");
  std::vector<double> forces(3 * s.vertex_count(), 0.0);
  std::vector<std::pair<double, std::size_t>> nodes(by_z.begin(), by_z.end());
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const double lo = k == 0 ? nodes[k].first : 0.5 * (nodes[k - 1].first + nodes[k].first);
    const double hi = k + 1 == nodes.size() ? nodes[k].first : 0.5 * (nodes[k].first + nodes[k + 1].first);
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

}  // namespace

LinerRunSummary run_liner(const Case& c, bool print) {
  const bool root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  print = print && root;
  const LinerStructureCase& sc = c.structure;
  const LinerLoadCase& l = sc.load;
  const meshes::HexMesh mesh = build_liner_mesh(c);
  structure::LinerModel model(mesh, sc.materials, sc.options, MPI_COMM_WORLD);
  const meshes::LinerProfile& p = c.mill.profile;
  const double z_mid = 0.5 * (sc.mesh.z0 + sc.mesh.z1);
  const unsigned sensor = model.add_lifter_sensor(
      structure::lifter_sensor_definition(p, sc.sensor_lifter, z_mid, sc.section_depth));
  const std::vector<double> full_load = load_forces(c, mesh, model.contact_surface());

  // The frame: the loaded lifter at the chosen sensor angle at t = 0; the Mill's speed if turning.
  const double lifter_sensor_angle = p.first_lifter_angle_deg + 360.0 * l.lifter / std::max(1u, p.lifter_count);
  structure::FrameState frame;
  frame.angle = (l.frame_angle_deg - lifter_sensor_angle) * kPi / 180.0;
  double largest_ball = 0;
  for (const auto& k : c.mill.classes)
    largest_ball = std::max(largest_ball, k.diameter);
  const double omega = l.rotation ? c.mill.fraction_of_critical *
                                        critical_speed_rpm(2 * p.liner_radius, largest_ball) * 2 * kPi / 60.0
                                  : 0.0;
  frame.omega = omega;
  frame.gravity = l.gravity ? Vector3{0, -9.81, 0} : Vector3{0, 0, 0};
  model.set_frame(frame);

  LinerRunSummary sum;
  sum.dofs = model.dof_count();
  sum.cells = model.cell_count();
  sum.critical_time_step = model.critical_time_step();
  const Vector3 applied = structure::total_force(full_load);
  for (int d = 0; d < 3; ++d)
    sum.applied_force[d] = applied[d];
  if (print)
    std::printf("tumbler liner: %llu hexahedra, %llu DoFs on %u rank(s); %s, %s of %g %s on the %s face of lifter "
                "%u; sensor lifter %u\n",
                sum.cells, sum.dofs, model.rank_count(),
                l.analysis == LinerLoadCase::Analysis::dynamic ? "explicit dynamics" : "static Newton",
                l.kind == LinerLoadCase::Kind::pressure ? "pressure" : "line load", l.magnitude,
                l.kind == LinerLoadCase::Kind::pressure ? "Pa" : "N/m",
                l.face == LinerLoadCase::Face::leading ? "leading" : l.face == LinerLoadCase::Face::trailing ? "trailing" : "top",
                l.lifter, sc.sensor_lifter);

  const std::string dir = c.run.output_directory;
  const std::string frames_dir = dir + "/liner_frames";
  if (root)
    std::filesystem::create_directories(frames_dir);
  MPI_Barrier(MPI_COMM_WORLD);
  std::unique_ptr<ResultFile> h5;
  if (root) {
    h5 = std::make_unique<ResultFile>(dir + "/liner.h5");
    h5->write_text("/case/text", c.text);
    h5->write_text("/case/source", c.source);
    h5->set_attribute("/liner", "dofs", double(sum.dofs));
    h5->set_attribute("/liner", "cells", double(sum.cells));
    h5->set_attribute("/liner", "critical_time_step", sum.critical_time_step);
    h5->set_attribute("/liner", "analysis", l.analysis == LinerLoadCase::Analysis::dynamic ? "dynamic" : "static");
  }
  std::vector<std::pair<double, std::string>> pvd;
  std::vector<double> ts, defl, sec_t, sec_r, vm, reac_x, reac_y, reac_z, kin, strain, energy_time;
  auto sample = [&](double time) {
    const auto r = model.read_lifter_sensor(sensor);
    const auto s = model.stress_summary();
    const auto e = model.energies();
    const Vector3 reaction = model.bolted_face_reaction();
    ts.push_back(time);
    defl.push_back(r.deflection);
    sec_t.push_back(r.section_tangential);
    sec_r.push_back(r.section_radial);
    vm.push_back(s.max_von_mises);
    reac_x.push_back(reaction[0]);
    reac_y.push_back(reaction[1]);
    reac_z.push_back(reaction[2]);
    kin.push_back(e.kinetic);
    strain.push_back(e.strain);
    // energies() belongs to the last completed integer step, a step before the state's time.
    energy_time.push_back(model.step_count() > 0 ? time - model.time_step() : time);
    sum.peak_von_mises = std::max(sum.peak_von_mises, s.max_von_mises);
    if (std::abs(r.deflection) > std::abs(sum.peak_tip_deflection))
      sum.peak_tip_deflection = r.deflection;
  };
  auto frame_out = [&](double time) {
    pvd.emplace_back(time, "liner_frames/" + model.write_vtu(frames_dir, "liner", unsigned(pvd.size())));
  };

  if (l.analysis == LinerLoadCase::Analysis::static_solve) {
    frame_out(0.0);
    for (unsigned k = 1; k <= l.load_steps; ++k) {
      model.set_surface_forces(scaled(full_load, double(k) / l.load_steps));
      const auto rep = model.solve_static();
      if (print)
        std::printf("  load %3.0f%%: %u Newton iterations, residual %.3e -> %.3e N\n", 100.0 * k / l.load_steps,
                    rep.iterations, rep.initial_residual, rep.final_residual);
      sample(double(k) / l.load_steps);
    }
    frame_out(1.0);
  } else {
    // Start from equilibrium under the frame's loads (gravity, centrifugal), so that only the load
    // case sets the liner moving, not a sudden gravity.
    if (l.gravity || l.rotation) {
      const auto rep = model.solve_static();
      if (print)
        std::printf("  initial equilibrium under the frame's body forces: %u Newton iterations\n", rep.iterations);
    }
    const double dt = sc.options.time_step_safety * sum.critical_time_step;
    model.set_time_step(dt);
    sum.time_step = dt;
    const auto n_steps = static_cast<unsigned long long>(std::ceil(l.duration / dt));
    if (print)
      std::printf("  time step %.3e s (%.2f x the critical %.3e s), %llu steps\n", dt, sc.options.time_step_safety,
                  sum.critical_time_step, n_steps);
    double next_sample = 0, next_frame = 0;
    for (unsigned long long s = 0; s <= n_steps; ++s) {
      const double t = model.time();
      if (t + 1e-12 * dt >= next_sample) {
        sample(t);
        next_sample += l.sample_interval;
      }
      if (l.frame_interval > 0 && t + 1e-12 * dt >= next_frame) {
        frame_out(t);
        next_frame += l.frame_interval;
      }
      if (s == n_steps)
        break;
      const double ramp = l.ramp_time > 0 ? std::min(1.0, t / l.ramp_time) : 1.0;
      model.set_surface_forces(scaled(full_load, ramp));
      structure::FrameState f = frame;
      f.angle = frame.angle + omega * t;
      model.set_frame(f);
      model.step();
    }
    if (l.frame_interval <= 0)
      frame_out(model.time());
    sum.steps = model.step_count();
  }

  const auto r = model.read_lifter_sensor(sensor);
  const auto st = model.stress_summary();
  const Vector3 reaction = model.bolted_face_reaction();
  sum.tip_deflection = r.deflection;
  sum.section_tangential = r.section_tangential;
  sum.section_radial = r.section_radial;
  sum.max_von_mises = st.max_von_mises;
  for (int d = 0; d < 3; ++d)
    sum.bolted_reaction[d] = reaction[d];
  structure::write_pvd(dir + "/liner.pvd", pvd, MPI_COMM_WORLD);
  if (root) {
    const std::string g = "/liner/";
    h5->write_vector(g + "time", ts, l.analysis == LinerLoadCase::Analysis::dynamic ? "s" : "load fraction");
    h5->write_vector(g + "tip_deflection", defl, "m");
    h5->write_vector(g + "section_force_tangential", sec_t, "N");
    h5->write_vector(g + "section_force_radial", sec_r, "N");
    h5->write_vector(g + "max_von_mises", vm, "Pa");
    h5->write_vector(g + "bolted_reaction_x", reac_x, "N");
    h5->write_vector(g + "bolted_reaction_y", reac_y, "N");
    h5->write_vector(g + "bolted_reaction_z", reac_z, "N");
    h5->write_vector(g + "energy_time", energy_time, l.analysis == LinerLoadCase::Analysis::dynamic ? "s" : "load fraction");
    h5->write_vector(g + "kinetic_energy", kin, "J");
    h5->write_vector(g + "strain_energy", strain, "J");
    h5->set_attribute("/liner", "applied_force_x", applied[0]);
    h5->set_attribute("/liner", "applied_force_y", applied[1]);
    h5->set_attribute("/liner", "time_step", sum.time_step);
    sum.result_file = h5->finalize();
  }
  if (print) {
    std::printf("  sensor lifter %u: tip deflection %.4f mm (tangential, + along the rotation), peak %.4f mm\n",
                sc.sensor_lifter, 1e3 * sum.tip_deflection, 1e3 * sum.peak_tip_deflection);
    std::printf("  section force behind it: tangential %.2f N, radial %.2f N\n", sum.section_tangential,
                sum.section_radial);
    std::printf("  peak von Mises stress %.4f MPa at (%.4f, %.4f, %.4f) m; largest over the run %.4f MPa\n",
                1e-6 * st.max_von_mises, st.max_von_mises_at[0], st.max_von_mises_at[1], st.max_von_mises_at[2],
                1e-6 * sum.peak_von_mises);
    std::printf("  applied load (%.2f, %.2f, %.2f) N; bolted-face reaction (%.2f, %.2f, %.2f) N (shell frame)\n",
                applied[0], applied[1], applied[2], reaction[0], reaction[1], reaction[2]);
    std::printf("  wrote %s, %s/liner.pvd and %zu VTU frame(s)\n", sum.result_file.c_str(), dir.c_str(), pvd.size());
  }
  return sum;
}

}  // namespace tumbler::coupling
