#include "tumbler/coupling/io/run_results.h"

#include <algorithm>
#include <cmath>

#include "tumbler/coupling/io/series_stream.h"
#include "tumbler/structure/liner_types.h"

namespace tumbler::coupling::io {
namespace {

std::string pair_name(const std::vector<std::string>& names, int a, int b) {
  auto label = [](const std::string& n) { return n == "steel" ? std::string("ball") : n; };
  return label(names[a]) + "-" + label(names[b]);
}

/// One lifter's by-angle statistics and its signature's features.
void write_signature(ResultFile& result,
                     const std::string& g,
                     const analysis::LifterRecord& r,
                     const analysis::LifterSignature& sig) {
  const std::string b = g + "/by_angle";
  result.write_vector(b + "/angle_deg", sig.deflection.angle_deg, "deg");
  const std::pair<const char*, const analysis::AngleBinnedSignal*> series[] = {
      {"deflection", &r.deflection_bins},
      {"contact_force", &r.force_bins},
      {"section_force_tangential", &r.section_bins},
      {"strain", &r.strain_bins}};
  const char* units[] = {"m", "N", "N", "1"};
  for (int q = 0; q < 4; ++q) {
    const analysis::AngleProfile a = series[q].second->profile(sig.first_revolution);
    const std::string name = b + "/" + series[q].first;
    result.write_vector(name + "_mean", a.mean, units[q]);
    result.write_vector(name + "_spread", a.spread, units[q]);
    result.write_vector(name + "_min", a.min, units[q]);
    result.write_vector(name + "_max", a.max, units[q]);
  }
  result.set_attribute(b, "first_revolution", double(sig.first_revolution));
  result.set_attribute(b, "revolutions_used", double(sig.deflection.revolutions_used));

  const analysis::SignatureFeatures& f = sig.features;
  const std::string fg = g + "/features";
  result.set_attribute(fg, "found", f.found ? 1.0 : 0.0);
  result.set_attribute(fg, "signal", std::string("-deflection (per-angle mean)"));
  result.set_attribute(fg, "message", f.message);
  result.set_attribute(fg, "covered_fraction", f.covered_fraction);
  result.set_attribute(fg, "toe_deg", f.toe_deg);
  result.set_attribute(fg, "shoulder_deg", f.shoulder_deg);
  result.set_attribute(fg, "largest_peak_deg", f.largest_peak_deg);
  result.set_attribute(fg, "largest_peak_height", f.largest_peak_height);
  result.set_attribute(fg, "peak_spacing_deg", f.peak_spacing_deg);
  result.set_attribute(fg, "baseline", f.baseline);
  result.set_attribute(fg, "noise", f.noise);
  result.write_vector(fg + "/peak_deg", f.peak_deg, "deg");
  result.write_vector(fg + "/peak_height", f.peak_height, "m");
  result.write_vector(fg + "/segment_start_deg",
                      std::vector<double>(f.segment_start_deg.begin(), f.segment_start_deg.end()),
                      "deg");
  result.write_vector(fg + "/segment_end_deg",
                      std::vector<double>(f.segment_end_deg.begin(), f.segment_end_deg.end()),
                      "deg");
}

}  // namespace

void write_case(ResultFile& result,
                const cases::Case& c,
                const std::string& version,
                const RunPlatform& platform,
                double time_step,
                std::size_t particles,
                bool deformable) {
  result.write_text("/case/parameters", c.text);
  result.set_attribute("/case", "tumbler_version", version);
  result.set_attribute("/case", "backend", platform.backend);
  result.set_attribute("/case", "precision", platform.precision);
  result.set_attribute("/case", "device", platform.device);
  result.set_attribute("/case", "time_step_s", time_step);
  result.set_attribute("/case", "particles", double(particles));
  result.set_attribute("/case", "liner", std::string(deformable ? "deformable" : "rigid"));
  set_run_status(result, kRunIncomplete);
}

void set_run_status(ResultFile& result, const std::string& status) {
  result.set_attribute("/case", "status", status);
  result.flush();
}

void stream_power(SeriesStream& out, const analysis::PowerRecord& power) {
  out.put("/time_series/time", power.time(), "s");
  out.put("/time_series/revolutions", power.revolutions(), "1");
  out.put("/time_series/torque", power.torque(), "N m");
  out.put("/time_series/power", power.power(), "W");
  out.put("/time_series/power_full_length", power.power_full_length(), "W");
  out.put("/power/revolution_mean", power.revolution_mean(), "W");
}

void stream_energy_ledger(SeriesStream& out, const analysis::EnergyLedger& ledger) {
  using Revolution = analysis::EnergyLedger::Revolution;
  auto column = [&ledger](double Revolution::*member) {
    std::vector<double> c;
    for (const Revolution& r : ledger.revolutions())
      c.push_back(r.*member);
    return c;
  };
  const std::pair<const char*, double Revolution::*> columns[] = {
      {"drive_work", &Revolution::drive_work},
      {"contact_dissipation", &Revolution::contact_dissipation},
      {"rubber_dissipation", &Revolution::rubber_dissipation},
      {"charge_energy_change", &Revolution::charge_energy_change},
      {"liner_energy_change", &Revolution::liner_energy_change},
      {"liner_work", &Revolution::liner_work},
      {"body_work", &Revolution::body_work},
      {"residual", &Revolution::residual}};
  for (const auto& [name, member] : columns)
    out.put(std::string("/energy/") + name, column(member), "J");
  out.put("/energy/relative_residual", column(&Revolution::relative_residual), "1");
}

void stream_liner_records(SeriesStream& out, const analysis::LinerSensors& sensors, bool final) {
  for (const analysis::LifterRecord& r : sensors.lifters()) {
    const std::string g = "/sensors/lifter_" + std::to_string(r.lifter);
    out.put(g + "/time", r.time, "s");
    out.put(g + "/angle_deg", r.angle, "deg");
    out.put(g + "/revolution", r.revolution, "1");
    out.put(g + "/deflection", r.deflection, "m");
    out.put(g + "/contact_force", r.force, "N");
    out.put(g + "/contact_force_tangential", r.force_t, "N");
    out.put(g + "/contact_force_radial", r.force_r, "N");
    out.put(g + "/section_force_tangential", r.section_t, "N");
    out.put(g + "/section_force_radial", r.section_r, "N");
    out.put(g + "/strain", r.strain, "1");
    if (!r.face_share.empty())
      for (int f = 0; f < analysis::kLifterFaces; ++f)
        out.put(g + "/" + analysis::lifter_face_name(analysis::LifterFace(f)),
                r.face_force[std::size_t(f)], "N");
  }
  out.put("/sensors/shell_angle_deg", sensors.shell_angle_deg(), "deg");
  out.put("/liner_stress/time", sensors.stress_time(), "s");
  out.put("/liner_stress/max_von_mises", sensors.max_von_mises(), "Pa");
  out.put("/liner_stress/smallest_volume_ratio", sensors.smallest_volume_ratio(), "1");
  // The last revolution's maximum grows until the revolution closes.
  const std::vector<double>& rev_max = sensors.revolution_max_von_mises();
  out.put("/liner_stress/revolution_max_von_mises", rev_max, "Pa",
          final || rev_max.empty() ? rev_max.size() : rev_max.size() - 1);
  for (std::size_t i = 0; i < sensors.probes().size(); ++i) {
    const analysis::StressProbe& q = sensors.probes()[i];
    const std::string g = "/liner_stress/points/point_" + std::to_string(i);
    out.put(g + "/von_mises", q.von_mises, "Pa");
    out.put(g + "/pressure", q.pressure, "Pa");
    out.put(g + "/strain", q.strain, "1");
  }
}

void stream_shell_records(SeriesStream& out, const analysis::ShellSensors& sensors) {
  for (const analysis::ShellSensorRecord& r : sensors.sensors()) {
    const std::string g = "/sensors/shell_" + std::to_string(r.index);
    out.put(g + "/time", r.time, "s");
    out.put(g + "/angle_deg", r.angle_deg, "deg");
    out.put(g + "/revolution", r.revolution, "1");
    out.put(g + "/shell_angle_deg", r.shell_angle_deg, "deg");
    out.put(g + "/acceleration_radial", r.acceleration_radial, "m/s^2");
    out.put(g + "/acceleration_tangential", r.acceleration_tangential, "m/s^2");
    out.put(g + "/hoop_strain", r.hoop_strain, "1");
    out.put(g + "/bolt_load", r.bolt_load, "N");
  }
}

void write_shell(ResultFile& result,
                 const analysis::ShellSensors& sensors,
                 const structure::RingShell& ring,
                 const cases::LinerStructureCase& structure) {
  const structure::ShellOptions& o = structure.options.shell;
  result.set_attribute("/shell", "model", std::string(structure::to_string(o.model)));
  result.set_attribute("/shell", "support", std::string(structure::to_string(o.support)));
  result.set_attribute("/shell", "thickness_m", o.thickness);
  result.set_attribute("/shell", "youngs_modulus_Pa", o.youngs_modulus);
  result.set_attribute("/shell", "poisson_ratio", o.poisson_ratio);
  result.set_attribute("/shell", "density_kg_m3", o.density);
  result.set_attribute("/shell", "damping_ratio", o.damping_ratio);
  result.set_attribute("/shell", "length_between_heads_m", o.length_between_heads);
  result.set_attribute("/shell", "slice_position", o.slice_position);
  result.set_attribute("/shell", "midline_radius_m", ring.midline_radius());
  result.set_attribute("/shell", "steel_mass_kg", ring.steel_mass());
  result.set_attribute("/shell", "harmonics", double(ring.harmonics()));
  result.set_attribute("/shell", "bolt_spacing_deg", structure.bolt_spacing_deg);
  std::vector<double> foundation;
  for (unsigned n = 0; n <= ring.harmonics(); ++n)
    foundation.push_back(ring.foundation_stiffness(n));
  result.write_vector("/shell/foundation_stiffness", foundation, "N/m^3");
  std::vector<double> f = ring.frequencies();
  f.resize(std::min<std::size_t>(f.size(), 40));
  result.write_vector("/shell/lowest_frequencies", f, "Hz");
  for (const analysis::ShellSensorRecord& r : sensors.sensors()) {
    const std::string g = "/sensors/shell_" + std::to_string(r.index);
    result.set_attribute(g, "sensor_angle_deg", r.sensor_angle_deg);
    result.set_attribute(g, "radius_m", sensors.outer_radius());
    result.set_attribute(g, "bolt_nodes", double(r.bolt_nodes.size()));
  }
}

void write_power(ResultFile& result, double mean_net_power_W, const cases::MillCase& mill) {
  result.set_attribute("/power", "mean_net_power_W", mean_net_power_W);
  result.set_attribute("/power", "slice_length_m", mill.slice_length);
  result.set_attribute("/power", "full_length_m", mill.full_length);
}

void write_spectra(ResultFile& result,
                   const charge::CollisionSpectrum& sp,
                   const std::vector<std::string>& material_names) {
  std::vector<double> edges;
  for (int b = 0; b <= sp.bins; ++b)
    edges.push_back(std::pow(10.0, sp.log10_min_energy + b / sp.bins_per_decade));
  result.write_vector("/spectra/bin_edges", edges, "J");
  result.set_attribute("/spectra", "useful_threshold_J", sp.useful_threshold);
  const int nm = int(material_names.size());
  for (int a = 0; a < nm; ++a)
    for (int b = a; b < nm; ++b) {
      const int type = charge::pair_type_index(a, b, nm);
      const std::string g = "/spectra/" + pair_name(material_names, a, b);
      std::vector<double> counts[2], energy[2];
      double total[2] = {0, 0};
      for (int kind = 0; kind < 2; ++kind)
        for (int bin = 0; bin < sp.bins; ++bin) {
          const std::size_t at = (std::size_t(type) * 2 + kind) * sp.bins + bin;
          counts[kind].push_back(double(sp.count[at]));
          energy[kind].push_back(sp.energy[at]);
          total[kind] += sp.energy[at];
        }
      result.write_vector(g + "/normal_count", counts[0], "1");
      result.write_vector(g + "/normal_energy", energy[0], "J");
      result.write_vector(g + "/shear_count", counts[1], "1");
      result.write_vector(g + "/shear_energy", energy[1], "J");
      result.set_attribute(g, "useful_share",
                           total[0] > 0 ? sp.useful_energy[type] / total[0] : 0.0);
      result.set_attribute(g, "useful_count", double(sp.useful_count[type]));
      result.set_attribute(g, "total_normal_energy_J", total[0]);
      result.set_attribute(g, "total_shear_energy_J", total[1]);
    }
}

void write_charge_field(ResultFile& result,
                        const analysis::ChargeFieldAverage& field,
                        const analysis::ChargeFieldAverage::ToeShoulder& ts) {
  const std::size_t nr = field.radius_edges().size() - 1, na = field.angle_edges_deg().size() - 1;
  result.write_vector("/charge_field/radius_edges", field.radius_edges(), "m");
  result.write_vector("/charge_field/angle_edges_deg", field.angle_edges_deg(), "deg");
  result.write_matrix("/charge_field/solid_fraction", nr, na, field.solid_fraction(), "1");
  result.write_matrix("/charge_field/velocity_radial", nr, na, field.radial_velocity(), "m/s");
  result.write_matrix("/charge_field/velocity_tangential", nr, na, field.tangential_velocity(),
                      "m/s");
  result.set_attribute("/charge_field", "toe_angle_deg", ts.toe_deg);
  result.set_attribute("/charge_field", "shoulder_angle_deg", ts.shoulder_deg);
  result.set_attribute("/charge_field", "samples", double(field.samples()));
  result.set_attribute(
      "/charge_field", "angle_convention",
      std::string("sensor: 0 deg at 9 o'clock, growing with the counterclockwise rotation"));
}

void write_energy_ledger(ResultFile& result, const analysis::EnergyLedger&) {
  result.set_attribute(
      "/energy", "balance",
      std::string(
          "drive_work = charge_energy_change + contact_dissipation + liner_energy_change + "
          "rubber_dissipation - body_work + residual; per slice, per completed revolution"));
}

void write_exchange(ResultFile& result, const exchange::LinerCoupler& coupler, bool periodic) {
  const exchange::CouplingTimers tm = coupler.timers();
  const exchange::ExchangePlan& plan = coupler.plan();
  result.set_attribute("/performance", "charge_seconds", tm.charge);
  result.set_attribute("/performance", "structure_seconds", tm.structure);
  result.set_attribute("/performance", "exchange_seconds", tm.exchange);
  if (coupler.liner().shell())
    result.set_attribute("/performance", "shell_seconds", coupler.liner().shell_seconds());
  result.set_attribute("/coupling", "charge_steps_per_exchange",
                       double(plan.charge_steps_per_exchange));
  result.set_attribute("/coupling", "structure_time_step_s", plan.structure_time_step);
  result.set_attribute("/coupling", "stable_structure_time_step_s",
                       coupler.stable_structure_time_step());
  result.set_attribute("/coupling", "contact_stiffness_N_per_m", plan.contact_stiffness);
  result.set_attribute("/coupling", "contact_damping_N_s_per_m", plan.contact_damping);
  result.set_attribute("/coupling", "added_mass_kg", coupler.added_mass());
  result.set_attribute("/coupling", "liner_mass_kg", plan.liner_mass);
  result.set_attribute("/coupling", "exchange_plan", plan.why);
  result.set_attribute(
      "/coupling", "axial",
      periodic ? "periodic charge slice, " +
                     std::string(structure::to_string(coupler.axial_constraint())) + " liner"
               : std::string("end walls, liner of the same length"));
}

void write_slurry(ResultFile& result, const exchange::SlurryCoupler& slurry) {
  const charge::SphFluid* fluid = slurry.fluid();
  if (!fluid)
    return;
  const charge::SphTimeStep& t = fluid->time_step();
  result.set_attribute("/slurry", "particles", double(fluid->fluid_count()));
  result.set_attribute("/slurry", "wall_particles", double(fluid->wall_particle_count()));
  result.set_attribute("/slurry", "volume_m3", slurry.volume());
  result.set_attribute("/slurry", "time_step_s", t.chosen);
  result.set_attribute("/slurry", "charge_steps_per_fluid_step",
                       double(slurry.charge_steps_per_fluid_step()));
  result.set_attribute("/slurry", "sound_speed_m_per_s", t.sound_speed);
  result.set_attribute("/slurry", "porosity_length_m", slurry.porosity_length());
  result.set_attribute("/slurry", "coupling", slurry.coupling());
  if (slurry.coupling() == "one-way porous")
    result.set_attribute("/slurry", "porous_diameter_m", slurry.sauter_diameter());
  result.set_attribute("/performance", "slurry_seconds", slurry.wall_seconds());
  const exchange::SlurryRecord& r = slurry.record();
  result.write_vector("/slurry/time", r.time, "s");
  result.write_vector("/slurry/torque", r.torque, "N m");
  result.write_vector("/slurry/power", r.power, "W");
  result.write_vector("/slurry/max_speed", r.max_speed, "m/s");
}

void write_slurry_field(ResultFile& result,
                        const analysis::ChargeFieldAverage& field,
                        const analysis::ChargeFieldAverage::ToeShoulder& ts,
                        const analysis::SlurryDistribution& d) {
  const std::size_t nr = field.radius_edges().size() - 1, na = field.angle_edges_deg().size() - 1;
  const std::string g = "/slurry/field";
  result.write_vector(g + "/radius_edges", field.radius_edges(), "m");
  result.write_vector(g + "/angle_edges_deg", field.angle_edges_deg(), "deg");
  result.write_matrix(g + "/volume_fraction", nr, na, field.solid_fraction(), "1");
  result.write_matrix(g + "/velocity_radial", nr, na, field.radial_velocity(), "m/s");
  result.write_matrix(g + "/velocity_tangential", nr, na, field.tangential_velocity(), "m/s");
  result.set_attribute(g, "samples", double(field.samples()));
  result.set_attribute(g, "toe_angle_deg", ts.found ? ts.toe_deg : 0.0);
  result.set_attribute(g, "shoulder_angle_deg", ts.found ? ts.shoulder_deg : 0.0);
  result.set_attribute(g, "bed_share", d.bed_share);
  result.set_attribute(g, "dilute_share", d.dilute_share);
  result.set_attribute(g, "pool_share", d.pool_share);
  result.set_attribute(g, "bed_saturation", d.bed_saturation);
  result.set_attribute(
      g, "angle_convention",
      std::string("sensor: 0 deg at 9 o'clock, growing with the counterclockwise rotation"));
}

void write_sensor_setting(ResultFile& result,
                          const analysis::LinerSensors& sensors,
                          const SensorSetting& setting) {
  result.set_attribute("/sensors", "mill_diameter_m", setting.mill_diameter_m);
  result.set_attribute("/sensors", "speed_rpm", setting.speed_rpm);
  result.set_attribute("/sensors", "full_speed_time_s", setting.full_speed_time_s);
  result.set_attribute(
      "/sensors", "angle_convention",
      std::string(
          "lifter angle: 0 deg at 9 o'clock, growing with the rotation (90 at the bottom)"));
  result.set_attribute(
      "/sensors", "deflection_convention",
      std::string("tip minus base displacement along the lifter's tangential direction (+ along "
                  "the rotation); the charge bends the lifter back, so loaded is negative"));
  for (const analysis::LifterRecord& r : sensors.lifters()) {
    const std::string g = "/sensors/lifter_" + std::to_string(r.lifter);
    result.set_attribute(g, "lifter", double(r.lifter));
    result.set_attribute(g, "sensor_angle_deg", r.frame.sensor_angle_deg);
  }
}

void write_sensors(ResultFile& result,
                   const analysis::LinerSensors& sensors,
                   double scale,
                   const SensorSetting& setting) {
  write_sensor_setting(result, sensors, setting);
  for (const analysis::LifterRecord& r : sensors.lifters()) {
    const std::string g = "/sensors/lifter_" + std::to_string(r.lifter);
    result.set_attribute(g, "scale_to_full_length", scale);
    result.set_attribute(g, "contact_force_lifter_vertices", double(r.vertices.size()));
    write_signature(result, g, r, sensors.signature(r));
  }
}

void write_liner_stress(ResultFile& result, const analysis::LinerSensors& sensors) {
  const structure::StressSummary& least = sensors.least_volume_ratio();
  result.set_attribute("/liner_stress", "least_volume_ratio", least.smallest_volume_ratio);
  result.set_attribute("/liner_stress", "least_volume_ratio_time_s",
                       sensors.least_volume_ratio_time());
  result.set_attribute("/liner_stress", "least_volume_ratio_at_x",
                       least.smallest_volume_ratio_at[0]);
  result.set_attribute("/liner_stress", "least_volume_ratio_at_y",
                       least.smallest_volume_ratio_at[1]);
  result.set_attribute("/liner_stress", "least_volume_ratio_at_z",
                       least.smallest_volume_ratio_at[2]);
  result.set_attribute("/liner_stress", "least_volume_ratio_step_ratio",
                       sensors.least_volume_ratio_step_ratio());
  const structure::StressSummary peak = sensors.measures().stress_maxima();
  result.set_attribute("/liner_stress", "steady_max_von_mises_Pa", peak.max_von_mises);
  result.set_attribute("/liner_stress", "steady_max_von_mises_at_x", peak.max_von_mises_at[0]);
  result.set_attribute("/liner_stress", "steady_max_von_mises_at_y", peak.max_von_mises_at[1]);
  for (std::size_t i = 0; i < sensors.probes().size(); ++i) {
    const analysis::StressProbe& q = sensors.probes()[i];
    const std::string g = "/liner_stress/points/point_" + std::to_string(i);
    result.write_vector(g + "/position", std::vector<double>{q.point[0], q.point[1], q.point[2]},
                        "m");
  }
}

void write_wear(ResultFile& result, const analysis::WearTotals& wear, double steady_duration) {
  const analysis::SurfaceTriangleMap& map = wear.triangles();
  const charge::WallWear& w = wear.totals();
  const std::size_t nt = wear.triangle_count();
  std::vector<double> centroid, pressure(nt), shear(nt), archard(nt);
  for (const auto& x : map.centroid)
    centroid.insert(centroid.end(), x.begin(), x.end());
  const double T = std::max(steady_duration, 1e-300);
  for (std::size_t t = 0; t < nt; ++t) {
    pressure[t] = w.normal_impulse[t] / (map.area[t] * T);
    shear[t] = w.shear_impulse[t] / (map.area[t] * T);
    archard[t] = wear.archard_volume(t);
  }
  result.write_matrix("/wear/centroid", nt, 3, centroid, "m");
  result.write_vector("/wear/area", map.area, "m^2");
  result.write_vector("/wear/part", std::vector<double>(map.part.begin(), map.part.end()), "1");
  result.write_vector("/wear/lifter", std::vector<double>(map.lifter.begin(), map.lifter.end()),
                      "1");
  result.write_vector("/wear/pitch_coordinate", map.pitch_coordinate, "m");
  for (const charge::WallWearField& f : charge::wall_wear_fields)
    result.write_vector(std::string("/wear/") + f.name, w.*f.member, f.unit);
  result.write_vector("/wear/archard_volume", archard, "m^3");
  result.write_vector("/wear/mean_pressure", pressure, "Pa");
  result.write_vector("/wear/mean_shear_stress", shear, "Pa");
  const cases::WearOptions& o = wear.options();
  result.set_attribute("/wear", "duration_s", steady_duration);
  result.set_attribute("/wear", "archard_specific_wear_rate", o.archard_specific_wear_rate);
  result.set_attribute("/wear", "impact_speed_threshold", o.impact_speed_threshold);
  result.set_attribute("/wear", "peak_impact_angle_deg", o.peak_impact_angle_deg);
  result.set_attribute("/wear", "pitch_length_m", map.pitch_length);
  result.set_attribute(
      "/wear", "part_names",
      std::string("plate,leading_side,leading_chamfer,top,trailing_chamfer,trailing_side,fillet"));
  result.set_attribute("/wear", "slice", std::string("per slice; the Mill's Length, not scaled"));
}

}  // namespace tumbler::coupling::io
