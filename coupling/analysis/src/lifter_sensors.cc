#include "tumbler/coupling/analysis/lifter_sensors.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tumbler/coupling/case/case_error.h"
#include "tumbler/meshes/angle_convention.h"

namespace tumbler::coupling::analysis {
namespace {

using meshes::kPi;

/// Whether the mesh tags its contact faces with their parts (the project's mesher does, a .msh
/// does not).
bool names_parts(const meshes::HexMesh& mesh) {
  for (const auto& f : mesh.faces)
    if (f.part >= 0)
      return true;
  return false;
}

/// The contact-surface vertices of lifter k's faces: those of every part but the plate; from a
/// .msh, which names no parts, those above the plate surface within the lifter's half pitch.
std::vector<std::uint32_t> lifter_vertices(const meshes::HexMesh& mesh,
                                           const structure::ContactSurface& s,
                                           const meshes::LinerProfile& p,
                                           unsigned k,
                                           const LifterFrame& frame) {
  const bool parts_known = names_parts(mesh);
  std::vector<char> on(s.vertex_count(), 0);
  const double half_pitch = kPi / std::max(1u, p.lifter_count);
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    const meshes::BoundaryFace& f = mesh.faces[s.triangle_face[t]];
    for (std::uint32_t v : s.triangles[t]) {
      const structure::Vector3& x = s.reference_position[v];
      bool mine;
      if (parts_known) {
        mine = f.lifter == int(k) && f.part != int(meshes::SurfacePart::plate);
      } else {
        const double radial = x[0] * frame.er[0] + x[1] * frame.er[1];
        const double across = x[0] * frame.et[0] + x[1] * frame.et[1];
        mine = radial < p.liner_radius - 1e-3 && std::abs(std::atan2(across, radial)) < half_pitch;
      }
      if (mine)
        on[v] = 1;
    }
  }
  std::vector<std::uint32_t> vertices;
  for (std::uint32_t v = 0; v < on.size(); ++v)
    if (on[v])
      vertices.push_back(v);
  return vertices;
}

/// Which face a contact face of a lifter is part of; -1 the plate.
int face_of_part(int part, bool leading_side_of_fillet) {
  switch (meshes::SurfacePart(part)) {
    case meshes::SurfacePart::leading_side:
    case meshes::SurfacePart::leading_chamfer:
      return int(LifterFace::leading);
    case meshes::SurfacePart::top:
      return int(LifterFace::top);
    case meshes::SurfacePart::trailing_side:
    case meshes::SurfacePart::trailing_chamfer:
      return int(LifterFace::trailing);
    case meshes::SurfacePart::fillet:
      return int(leading_side_of_fillet ? LifterFace::leading : LifterFace::trailing);
    case meshes::SurfacePart::plate:
      break;
  }
  return -1;
}

}  // namespace

const char* lifter_face_name(LifterFace face) {
  switch (face) {
    case LifterFace::leading:
      return "contact_force_leading";
    case LifterFace::top:
      return "contact_force_top";
    case LifterFace::trailing:
      return "contact_force_trailing";
  }
  return "";
}

std::vector<std::array<double, kLifterFaces>> lifter_face_shares(
    const meshes::HexMesh& mesh,
    const structure::ContactSurface& s,
    unsigned k,
    const LifterFrame& frame,
    const std::vector<std::uint32_t>& vertices) {
  if (!names_parts(mesh))
    return {};
  auto across = [&](std::uint32_t v) {
    const structure::Vector3& x = s.reference_position[v];
    return x[0] * frame.et[0] + x[1] * frame.et[1];
  };
  // The leading side's sign along e_t, for the fillets (which the mesh does not tell apart).
  double leading_across = 0;
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    const meshes::BoundaryFace& f = mesh.faces[s.triangle_face[t]];
    if (f.lifter == int(k) && f.part == int(meshes::SurfacePart::leading_side))
      for (std::uint32_t v : s.triangles[t])
        leading_across += across(v);
  }
  std::vector<std::array<bool, kLifterFaces>> on(s.vertex_count(), {false, false, false});
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    const meshes::BoundaryFace& f = mesh.faces[s.triangle_face[t]];
    if (f.lifter != int(k))
      continue;
    for (std::uint32_t v : s.triangles[t]) {
      const int face = face_of_part(f.part, across(v) * leading_across > 0);
      if (face >= 0)
        on[v][std::size_t(face)] = true;
    }
  }
  std::vector<std::array<double, kLifterFaces>> share(vertices.size(), {0, 0, 0});
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const auto& faces = on[vertices[i]];
    const int count = int(faces[0]) + int(faces[1]) + int(faces[2]);
    for (int f = 0; f < kLifterFaces; ++f)
      share[i][std::size_t(f)] = faces[std::size_t(f)] ? 1.0 / count : 0.0;
  }
  return share;
}

LifterFrame lifter_frame(const meshes::LinerProfile& p, unsigned k) {
  const double phi = meshes::lifter_centre_math_angle_rad(p, k);
  return {{std::cos(phi), std::sin(phi), 0.0},
          {-std::sin(phi), std::cos(phi), 0.0},
          meshes::lifter_centre_sensor_angle_deg(p, k)};
}

Point3 lifter_point(const meshes::LinerProfile& p,
                    const LifterFrame& f,
                    std::array<double, 2> uv,
                    double z) {
  const double r = p.liner_radius - uv[1];
  return {r * f.er[0] + uv[0] * f.et[0], r * f.er[1] + uv[0] * f.et[1], z};
}

LinerSensors::LinerSensors(const cases::Case& c,
                           const meshes::HexMesh& mesh,
                           structure::LinerMeasures& measures)
    : measures_(measures) {
  const cases::LinerStructureCase& sc = c.structure;
  const meshes::LinerProfile& p = c.mill.profile;
  const double z_mid = 0.5 * (sc.mesh.z0 + sc.mesh.z1);
  std::vector<unsigned> lifters = sc.sensor_lifters;
  if (lifters.empty())
    for (unsigned k = 0; k < p.lifter_count; ++k)
      lifters.push_back(k);
  for (unsigned k : lifters) {
    LifterRecord r;
    r.lifter = k;
    r.frame = lifter_frame(p, k);
    try {
      r.sensor = measures.add_lifter_sensor(
          structure::lifter_sensor_definition(p, k, z_mid, sc.section_depth));
    } catch (const std::invalid_argument& e) {
      throw cases::CaseError("Sensors/Lifters", e.what());
    }
    const Point3 gauge = lifter_point(p, r.frame, sc.strain_gauge_position, z_mid);
    const Point3 dir =
        sc.strain_gauge_radial ? Point3{-r.frame.er[0], -r.frame.er[1], 0.0} : r.frame.et;
    try {
      r.gauge = measures.add_point_probe({gauge, dir});
    } catch (const std::invalid_argument& e) {
      throw cases::CaseError("Sensors/Strain gauge position",
                             fmt::format("lifter {}: {}", k, e.what()));
    }
    r.vertices = lifter_vertices(mesh, measures.contact_surface(), p, k, r.frame);
    r.face_share = lifter_face_shares(mesh, measures.contact_surface(), k, r.frame, r.vertices);
    lifters_.push_back(std::move(r));
  }
  const LifterFrame first = lifter_frame(p, sc.sensor_lifter);
  for (std::size_t i = 0; i < sc.stress_points.size(); ++i) {
    StressProbe q;
    q.point = lifter_point(p, first, sc.stress_points[i], z_mid);
    try {
      q.probe = measures.add_point_probe({q.point, {-first.er[0], -first.er[1], 0.0}});
    } catch (const std::invalid_argument& e) {
      throw cases::CaseError("Sensors/Stress points", fmt::format("point {}: {}", i + 1, e.what()));
    }
    probes_.push_back(std::move(q));
  }
}

void LinerSensors::record_impulse(const std::vector<double>& impulse, double duration) {
  for (LifterRecord& r : lifters_) {
    for (std::size_t i = 0; i < r.vertices.size(); ++i) {
      const double* j = &impulse[3 * std::size_t(r.vertices[i])];
      for (std::size_t d = 0; d < 3; ++d)
        r.impulse[d] += j[d];
      if (!r.face_share.empty())
        for (std::size_t f = 0; f < kLifterFaces; ++f)
          for (std::size_t d = 0; d < 3; ++d)
            r.face_impulse[f][d] += r.face_share[i][f] * j[d];
    }
    r.impulse_time += duration;
  }
}

void LinerSensors::start_steady_state(double shell_angle) {
  steady_angle_ = shell_angle;
  measures_.reset_stress_maxima();
}

void LinerSensors::sample(double time, double shell_angle) {
  const double shell_deg = shell_angle * 180.0 / kPi;
  const bool steady = steady_angle_ >= 0;
  shell_angle_deg_.push_back(shell_deg);
  for (LifterRecord& r : lifters_) {
    const structure::LifterSensorReading s = measures_.read_lifter_sensor(r.sensor);
    const structure::PointProbeReading g = measures_.read_point_probe(r.gauge);
    const double dt = std::max(r.impulse_time, 1e-300);
    const Point3 F{r.impulse[0] / dt, r.impulse[1] / dt, r.impulse[2] / dt};
    if (!r.face_share.empty())
      for (std::size_t f = 0; f < kLifterFaces; ++f) {
        const Point3& j = r.face_impulse[f];
        r.face_force[f].push_back(std::sqrt(j[0] * j[0] + j[1] * j[1] + j[2] * j[2]) / dt);
        r.face_impulse[f] = {0, 0, 0};
      }
    r.impulse = {0, 0, 0};
    r.impulse_time = 0;
    const double unwrapped = r.frame.sensor_angle_deg + shell_deg;
    const double ft = F[0] * r.frame.et[0] + F[1] * r.frame.et[1];
    const double fr = -(F[0] * r.frame.er[0] + F[1] * r.frame.er[1]);
    const double fmag = std::sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]);
    r.time.push_back(time);
    r.angle.push_back(meshes::wrap_degrees(unwrapped));
    r.revolution.push_back(steady ? (shell_angle - steady_angle_) / (2 * kPi) : 0.0);
    r.deflection.push_back(s.deflection);
    r.force.push_back(fmag);
    r.force_t.push_back(ft);
    r.force_r.push_back(fr);
    r.section_t.push_back(s.section_tangential);
    r.section_r.push_back(s.section_radial);
    r.strain.push_back(g.strain);
    if (steady) {
      r.deflection_bins.add(unwrapped, s.deflection);
      r.force_bins.add(unwrapped, fmag);
      r.section_bins.add(unwrapped, s.section_tangential);
      r.strain_bins.add(unwrapped, g.strain);
    }
  }
  for (StressProbe& q : probes_) {
    const structure::PointProbeReading g = measures_.read_point_probe(q.probe);
    q.von_mises.push_back(g.von_mises);
    q.pressure.push_back(g.pressure);
    q.strain.push_back(g.strain);
  }
  stress_time_.push_back(time);
  const structure::StressSummary now = measures_.stress_summary();
  max_von_mises_.push_back(now.max_von_mises);
  smallest_volume_ratio_.push_back(now.smallest_volume_ratio);
  if (now.smallest_volume_ratio < least_volume_ratio_.smallest_volume_ratio) {
    least_volume_ratio_ = now;
    least_volume_ratio_time_ = time;
    if (check_dt_ > 0 && now.smallest_volume_ratio < kStepCheckVolumeRatio &&
        now.smallest_volume_ratio < last_checked_volume_ratio_ - kStepCheckSpacing) {
      // Every cell strained beyond 1e-3 takes its tangent: at nu = 0.463 the bulk tangent grows
      // about as J^-13.5, so even a cell at J = 0.98 is 1.3 times stiffer than undeformed.
      step_margin_ = measures_.step_margin(check_k_, check_c_, 1e-3);
      least_volume_ratio_step_ratio_ = check_dt_ / step_margin_.critical_time_step;
      last_checked_volume_ratio_ = now.smallest_volume_ratio;
    }
  }
  if (steady) {
    measures_.update_stress_maxima();
    const int rev = int(std::floor((shell_angle - steady_angle_) / (2 * kPi)));
    if (rev != revolution_of_max_) {
      revolution_max_von_mises_.push_back(0.0);
      revolution_of_max_ = rev;
    }
    revolution_max_von_mises_.back() =
        std::max(revolution_max_von_mises_.back(), max_von_mises_.back());
  }
}

int LinerSensors::first_steady_revolution(const LifterRecord& r) const {
  if (steady_angle_ < 0 || r.time.empty())
    return 0;
  const int r0 = int(std::floor((r.frame.sensor_angle_deg + steady_angle_ * 180.0 / kPi) / 360.0));
  const int last = int(std::floor(
      (r.frame.sensor_angle_deg + r.revolution.back() * 360.0 + steady_angle_ * 180.0 / kPi) /
      360.0));
  return last >= r0 + 2 ? r0 + 2 : last >= r0 + 1 ? r0 + 1 : r0;
}

LifterSignature LinerSensors::signature(const LifterRecord& r) const {
  LifterSignature s;
  s.first_revolution = first_steady_revolution(r);
  s.deflection = r.deflection_bins.profile(s.first_revolution);
  std::vector<double> load(s.deflection.mean.size());
  for (std::size_t i = 0; i < load.size(); ++i)
    load[i] = -s.deflection.mean[i];
  s.features = extract_signature_features(s.deflection.angle_deg, load);
  return s;
}

SignatureSummary LinerSensors::signature_summary() const {
  SignatureSummary s;
  if (lifters_.empty())
    return s;
  const LifterRecord& r = lifters_.front();
  const LifterSignature sig = signature(r);
  const AngleProfile force = r.force_bins.profile(sig.first_revolution);
  const SignatureFeatures& f = sig.features;
  s.found = f.found;
  s.toe_deg = f.toe_deg;
  s.shoulder_deg = f.shoulder_deg;
  s.largest_peak_deg = f.largest_peak_deg;
  s.peak_spacing_deg = f.peak_spacing_deg;
  for (double x : force.mean)
    if (std::isfinite(x))
      s.peak_contact_force = std::max(s.peak_contact_force, x);
  for (double x : sig.deflection.mean)
    if (std::isfinite(-x))
      s.peak_deflection = std::max(s.peak_deflection, -x);
  return s;
}

void LinerSensors::check_step_at_compression(double dt,
                                             double contact_stiffness,
                                             double contact_damping) {
  check_dt_ = dt;
  check_k_ = contact_stiffness;
  check_c_ = contact_damping;
}

}  // namespace tumbler::coupling::analysis
