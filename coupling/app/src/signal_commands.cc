#include "tumbler/coupling/app/signal_commands.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "tumbler/coupling/app/plot_module.h"
#include "tumbler/coupling/io/result_file.h"
#include "tumbler/coupling/io/result_reader.h"
#include "tumbler/coupling/io/run_results.h"
#include "tumbler/coupling/signal/result_sensors.h"
#include "tumbler/coupling/signal/signal_record.h"
#include "tumbler/coupling/signal/signal_units.h"

namespace tumbler::coupling::app {
namespace {

namespace fs = std::filesystem;
using namespace tumbler::coupling::signal;

std::string stem_beside(const std::string& file, const std::string& suffix) {
  fs::path p(file);
  if (p.extension() == ".partial")
    p.replace_extension();
  return (p.parent_path() / (p.stem().string() + suffix)).string();
}

std::string file_name(const std::string& sensor) {
  std::string s = sensor;
  for (char& c : s)
    if (c == '/')
      c = '_';
  return s;
}

void require_file(const std::string& path) {
  if (!fs::is_regular_file(path))
    throw std::invalid_argument(path + ": no such file");
}

/// A result file opened for its sensors: refused when the run did not finish, unless `partial`
/// (a running run's .partial file, or a stopped run's), which is then said.
void require_complete(const io::ResultReader& result, bool partial) {
  const std::string status = result.run_status();
  if (status == io::kRunComplete)
    return;
  if (!partial)
    throw std::invalid_argument(result.path() + ": the run's status is '" + status +
                                "', not complete; its sensor records may be cut short "
                                "(--partial reads the passages it recorded)");
  std::printf("  %s: the run's status is '%s': its complete passages so far\n",
              result.path().c_str(), status.c_str());
}

/// A run's result file (result.h5, or result.h5.partial while it runs), not a record (.csv).
bool is_result_file(const std::string& path) {
  const std::string name = fs::path(path).filename().string();
  auto ends_with = [&name](const std::string& tail) {
    return name.size() >= tail.size() &&
           name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  return ends_with(".h5") || ends_with(".h5.partial");
}

void write_signals_h5(const std::string& path, const std::vector<SignalRecord>& records) {
  io::ResultFile h5(path);
  h5.set_attribute("/", "format", std::string(kSignalFormat));
  for (const SignalRecord& r : records) {
    const std::string g = "/" + r.get("sensor");
    for (const auto& [key, value] : r.header)
      h5.set_attribute(g, key, value);
    const std::string unit = r.get("units");
    h5.write_vector(g + "/time_s", r.time, "s");
    h5.write_vector(g + "/revolution", r.revolution, "1");
    h5.write_vector(g + "/shell_angle_deg", r.shell_angle_deg, "deg");
    h5.write_vector(g + "/value", r.value, unit);
  }
  h5.finalize();
}

const char* spread_text(const FeatureSpread& f, char* buffer, std::size_t size) {
  if (f.count == 0)
    std::snprintf(buffer, size, "-");
  else if (f.count == 1)
    std::snprintf(buffer, size, "%.1f (1 passage)", f.mean);
  else
    std::snprintf(buffer, size, "%.1f +- %.1f (%d)", f.mean, f.spread, f.count);
  return buffer;
}

/// One simulated realisation: a result file's raw field (its complete passages at full speed) or a record's, in the unit it is compared in.
struct SimulatedRecord {
  PassageProfiles passages;
  double load_sign = 1, si_per_unit = 1;
  std::string unit, name;
};

/// `measured`: the record it is compared with (its sensor the default, its unit the one read
/// in where the dimensions agree), or null for the features alone.
SimulatedRecord read_simulated(const std::string& file,
                               const CompareCommand& command,
                               const SignalRecord* measured,
                               const Unit* measured_unit) {
  require_file(file);
  SimulatedRecord out;
  if (!is_result_file(file)) {
    const SignalRecord r = read_signal_csv(file);
    out.passages = passage_profiles({turning_samples(r)}, 0);
    out.load_sign = std::isfinite(r.number("load_sign")) ? r.number("load_sign") : 1.0;
    out.unit = r.get("units");
    out.si_per_unit = unit_named(out.unit, file + ": units").si_per_unit;
    out.name = r.get("sensor").empty() ? file : r.get("sensor");
    return out;
  }
  const io::ResultReader result(file);
  require_complete(result, command.partial);
  const ResultSensorSetting setting = result_sensor_setting(result);
  const std::string sensor =
      command.sensor.empty() && measured ? measured->get("sensor") : command.sensor;
  std::vector<std::string> names =
      expand_sensor_names(result, {sensor.empty() ? std::string("all") : sensor});
  const std::string quantity = names.front().substr(names.front().find('/') + 1);
  if (command.pool_lifters) {
    names.clear();
    for (const std::string& lifter : expand_sensor_names(result, {"all"}))
      names.push_back(lifter.substr(0, lifter.find('/') + 1) + quantity);
  } else {
    names.resize(1);
  }
  const Dimension dimension = quantity_dimension(quantity, names.front());
  out.unit = measured_unit && measured_unit->dimension == dimension ? measured_unit->name
                                                                    : default_unit(dimension);
  out.si_per_unit = unit_named(out.unit, "units").si_per_unit;
  std::vector<TurningSamples> samples;
  for (const std::string& name : names) {
    const ResultSensor s = read_result_sensor(result, name);
    out.load_sign = s.load_sign;
    const double from =
        setting.full_speed_time_s + command.skip_revolutions * 60 / setting.speed_rpm;
    samples.push_back(turning_samples(s, from, out.si_per_unit));
  }
  out.passages = passage_profiles(samples, 0);
  out.name = names.size() == 1
                 ? names.front()
                 : "every lifter's " + quantity + ", " + std::to_string(names.size()) + " lifters";
  return out;
}

}  // namespace

void run_signal_command(const SignalCommand& command) {
  require_file(command.result_file);
  const io::ResultReader result(command.result_file);
  require_complete(result, command.partial);
  const ResultSensorSetting setting = result_sensor_setting(result);
  const std::vector<std::string> names = expand_sensor_names(result, command.sensors);
  if (names.empty())
    throw std::invalid_argument(command.result_file + ": no sensor lifter recorded");
  // Every record is made (and every setting checked) before anything is written.
  std::vector<SignalRecord> records;
  for (const std::string& name : names) {
    const ResultSensor sensor = read_result_sensor(result, name);
    const DaqRecord daq =
        acquire(sensor.field, quantity_dimension(sensor.quantity, name), command.daq);
    records.push_back(
        make_signal_record(sensor, setting, daq, "tumbler signal " + command.result_file));
  }
  const std::string out =
      command.out_dir.empty() ? stem_beside(command.result_file, "_signals") : command.out_dir;
  fs::create_directories(out);
  std::vector<std::string> csvs;
  for (const SignalRecord& r : records) {
    csvs.push_back((fs::path(out) / (file_name(r.get("sensor")) + ".csv")).string());
    write_signal_csv(csvs.back(), r);
  }
  const std::string h5 = (fs::path(out) / "signals.h5").string();
  write_signals_h5(h5, records);
  const SignalRecord& first = records.front();
  std::printf("tumbler signal: %zu record%s of %s (%s, %s Hz, %zu samples each)\n", records.size(),
              records.size() == 1 ? "" : "s", command.result_file.c_str(),
              first.get("units").c_str(), first.get("sample_rate_Hz").c_str(), first.value.size());
  for (const auto& [key, value] : first.header)
    if (key == "anti_alias" || key == "noise_rms" || key == "adc")
      std::printf("  %s: %s\n", key.c_str(), value.c_str());
  std::printf("  CSV: %s/<sensor>.csv; HDF5: %s\n", out.c_str(), h5.c_str());
  std::vector<std::string> args = {"--out", out};
  args.insert(args.end(), csvs.begin(), csvs.end());
  if (run_plot_script("plot_signal.py", args))
    std::printf("  PNG: %s/<sensor>.png\n", out.c_str());
}

namespace {

/// The simulated side: each realisation's passages, in one unit, and their pool.
struct SimulatedSide {
  std::vector<SimulatedRecord> realisations;
  PassageProfiles pooled;
  std::string files;  ///< the files, comma-separated
};

SimulatedSide read_simulated_side(const CompareCommand& command,
                                  const SignalRecord* measured,
                                  const Unit* measured_unit) {
  if (command.simulated.empty())
    throw std::invalid_argument("compare: no simulated record");
  if (!(command.skip_revolutions >= 0))
    throw std::invalid_argument("compare: --skip-revolutions must be >= 0, got " +
                                std::to_string(command.skip_revolutions));
  SimulatedSide side;
  for (const std::string& file : command.simulated)
    side.realisations.push_back(read_simulated(file, command, measured, measured_unit));
  std::vector<PassageProfiles> parts;
  for (std::size_t k = 0; k < side.realisations.size(); ++k) {
    if (side.realisations[k].unit != side.realisations.front().unit)
      throw std::invalid_argument(command.simulated[k] + ": in " + side.realisations[k].unit +
                                  ", the first simulated record in " +
                                  side.realisations.front().unit);
    parts.push_back(side.realisations[k].passages);
  }
  side.pooled = pool_passages(parts);
  for (const std::string& f : command.simulated)
    side.files += (side.files.empty() ? "" : ", ") + f;
  return side;
}

/// A feature over each realisation's own mean: the run-to-run spread (passages of one run share
/// its charge and are not independent of each other).
FeatureSpread over_realisations(const std::vector<RecordFeatures>& each,
                                double analysis::SignatureFeatures::*feature) {
  std::vector<double> v;
  for (const RecordFeatures& f : each)
    if (f.of_mean.found && std::isfinite(f.of_mean.*feature))
      v.push_back(f.of_mean.*feature);
  return feature_spread(v);
}

std::vector<RecordFeatures> each_realisation(const SimulatedSide& side) {
  std::vector<RecordFeatures> each;
  for (const SimulatedRecord& r : side.realisations)
    each.push_back(record_features(r.passages, r.load_sign));
  return each;
}

/// The simulated side's features alone (no measured record): of the pooled mean, over the
/// passages and over the realisations; <out>/features.csv with the comparison's first columns.
void print_simulated_features(const CompareCommand& command) {
  const SimulatedSide side = read_simulated_side(command, nullptr, nullptr);
  const SimulatedRecord& first = side.realisations.front();
  const RecordFeatures f = record_features(side.pooled, first.load_sign);
  const std::vector<RecordFeatures> each = each_realisation(side);
  const std::string out = command.out_dir.empty()
                              ? stem_beside(command.simulated.front(), "_features")
                              : command.out_dir;
  fs::create_directories(out);
  const std::size_t n = side.realisations.size();
  std::printf("tumbler compare: features of simulated %s (%s: %zu realisation%s, %d passage%s)\n",
              first.name.c_str(), side.files.c_str(), n, n == 1 ? "" : "s", f.passages,
              f.passages == 1 ? "" : "s");
  std::printf("  angles: sensor convention, 0 at 9 o'clock, growing with the rotation\n");
  std::printf("  %-13s %-12s %-22s %s\n", "feature [deg]", "of the mean", "over passages",
              "over realisations (each one's mean)");
  std::ofstream csv((fs::path(out) / "features.csv").string());
  csv << "# features of the per-angle mean of the pooled passages [deg, sensor convention]; over "
         "passages and over realisations (each realisation's own mean): mean, standard "
         "deviation, count\n";
  csv << "feature,simulated,simulated_passage_mean,simulated_passage_spread,simulated_passages,"
         "simulated_realisation_mean,simulated_realisation_spread,simulated_realisations\n";
  using F = analysis::SignatureFeatures;
  const struct {
    const char* name;
    double of_mean;
    FeatureSpread passages, realisations;
  } rows[] = {
      {"toe", f.of_mean.toe_deg, f.toe, over_realisations(each, &F::toe_deg)},
      {"shoulder", f.of_mean.shoulder_deg, f.shoulder, over_realisations(each, &F::shoulder_deg)},
      {"largest peak", f.of_mean.largest_peak_deg, f.largest_peak,
       over_realisations(each, &F::largest_peak_deg)},
      {"peak spacing", f.of_mean.peak_spacing_deg, f.peak_spacing,
       over_realisations(each, &F::peak_spacing_deg)}};
  for (const auto& r : rows) {
    char a[48], b[48];
    std::printf("  %-13s %-12.1f %-22s %s\n", r.name, r.of_mean,
                spread_text(r.passages, a, sizeof a),
                n > 1 ? spread_text(r.realisations, b, sizeof b) : "-");
    csv << r.name << "," << r.of_mean << "," << r.passages.mean << "," << r.passages.spread << ","
        << r.passages.count << "," << r.realisations.mean << "," << r.realisations.spread << ","
        << r.realisations.count << "\n";
  }
  if (!f.of_mean.found)
    std::printf("  (the mean signature has no features: %s)\n", f.of_mean.message.c_str());
  std::printf("  written: %s/features.csv\n", out.c_str());
}

}  // namespace

void run_compare_command(const CompareCommand& command) {
  if (command.measured.empty()) {
    print_simulated_features(command);
    return;
  }
  require_file(command.measured);
  const SignalRecord measured = read_signal_csv(command.measured);
  const Unit measured_unit = unit_named(measured.get("units"), command.measured + ": units");

  const SimulatedSide side = read_simulated_side(command, &measured, &measured_unit);
  const std::vector<SimulatedRecord>& realisations = side.realisations;
  const PassageProfiles& simulated = side.pooled;
  const double simulated_load_sign = realisations.front().load_sign;
  const double simulated_si = realisations.front().si_per_unit;
  const std::string simulated_unit = realisations.front().unit;
  const std::string simulated_name = realisations.front().name;
  const std::string& simulated_files = side.files;
  const Unit sim_unit = unit_named(simulated_unit, "units");
  const bool same =
      sim_unit.dimension == measured_unit.dimension && sim_unit.dimension != Dimension::voltage;
  const PassageProfiles measured_profiles = passage_profiles({turning_samples(measured)}, 0);
  const Comparison c = compare_records(simulated, simulated_load_sign, same ? simulated_si : NAN,
                                       measured_profiles, measured.number("load_sign"),
                                       same ? measured_unit.si_per_unit : NAN, command.options);
  const std::string out =
      command.out_dir.empty() ? stem_beside(command.measured, "_compare") : command.out_dir;
  fs::create_directories(out);

  const std::string calibration = to_string(command.options.calibration);
  std::printf(
      "tumbler compare: simulated %s (%s: %zu realisation%s, %d passage%s) against measured %s "
      "(%d passage%s)\n",
      simulated_name.c_str(), simulated_files.c_str(), realisations.size(),
      realisations.size() == 1 ? "" : "s", c.simulated_features.passages,
      c.simulated_features.passages == 1 ? "" : "s", command.measured.c_str(),
      c.measured_features.passages, c.measured_features.passages == 1 ? "" : "s");
  std::printf(
      "  angles: sensor convention, 0 at 9 o'clock, growing with the rotation; each "
      "record's features in its own angle\n");
  std::printf(
      "  alignment: the measured record shifted by %+.2f deg lines up (searched +-%.0f deg); "
      "correlation %.3f after alignment\n",
      c.shift_deg, command.options.max_shift_deg, c.correlation);
  std::printf(
      "  calibration (%s): simulated = %.6g x measured [%s per %s] %+.6g %s; load reads "
      "%s in the measured record\n",
      calibration.c_str(), c.gain, simulated_unit.c_str(), measured_unit.name.c_str(), c.offset,
      simulated_unit.c_str(), c.measured_load_sign > 0 ? "positive" : "negative");
  std::printf(
      "  shape: rms %.4g %s after alignment and calibration (%.1f%% of the simulated "
      "range, %.4g %s)\n",
      c.rms, simulated_unit.c_str(), 100 * c.rms / std::max(c.simulated_range, 1e-300),
      c.simulated_range, simulated_unit.c_str());

  struct Row {
    const char* name;
    double simulated, measured;
    FeatureSpread s, m, realisation;
  };
  const RecordFeatures& fs_ = c.simulated_features;
  const RecordFeatures& fm = c.measured_features;
  const std::vector<RecordFeatures> each = each_realisation(side);
  auto over = [&each](double analysis::SignatureFeatures::*feature) {
    return over_realisations(each, feature);
  };
  using F = analysis::SignatureFeatures;
  const Row rows[] = {
      {"toe", fs_.of_mean.toe_deg, fm.of_mean.toe_deg, fs_.toe, fm.toe, over(&F::toe_deg)},
      {"shoulder", fs_.of_mean.shoulder_deg, fm.of_mean.shoulder_deg, fs_.shoulder, fm.shoulder,
       over(&F::shoulder_deg)},
      {"largest peak", fs_.of_mean.largest_peak_deg, fm.of_mean.largest_peak_deg, fs_.largest_peak,
       fm.largest_peak, over(&F::largest_peak_deg)},
      {"peak spacing", fs_.of_mean.peak_spacing_deg, fm.of_mean.peak_spacing_deg, fs_.peak_spacing,
       fm.peak_spacing, over(&F::peak_spacing_deg)}};
  const bool by_realisation = realisations.size() > 1;
  std::printf("  %-13s %-10s %-22s %-10s %-22s %s\n", "feature [deg]", "simulated",
              by_realisation ? "over realisations" : "over passages", "measured", "over passages",
              "measured - simulated");
  std::ofstream csv((fs::path(out) / "features.csv").string());
  csv << "# features of the per-angle mean of each record [deg, sensor convention]; over "
         "passages and over realisations: mean, standard deviation, count; the difference's "
         "standard error from the simulated realisations' spread (two or more) or passage spread, "
         "and the measured passage spread\n";
  csv << "feature,simulated,simulated_passage_mean,simulated_passage_spread,simulated_passages,"
         "simulated_realisation_mean,simulated_realisation_spread,simulated_realisations,"
         "measured,measured_passage_mean,measured_passage_spread,measured_passages,difference,"
         "difference_standard_error,beyond_two_standard_errors\n";
  for (const Row& r : rows) {
    // The two means' difference against its standard error: the simulated side's from the
    // run-to-run spread when there are realisations, else from its passages'.
    const double d = r.measured - r.simulated;
    const FeatureSpread& sim = by_realisation ? r.realisation : r.s;
    const double se =
        sim.count > 1 && r.m.count > 1
            ? std::sqrt(sim.spread * sim.spread / sim.count + r.m.spread * r.m.spread / r.m.count)
            : NAN;
    char a[48], b[48], verdict[80];
    if (!std::isfinite(d))
      std::snprintf(verdict, sizeof verdict, "-");
    else if (!std::isfinite(se))
      std::snprintf(verdict, sizeof verdict, "%+.1f (no spread: too few passages or runs)", d);
    else
      std::snprintf(
          verdict, sizeof verdict, "%+.1f +- %.1f (%s)", d, se,
          std::abs(d) > 2 * se ? "differs: beyond 2 standard errors" : "within 2 standard errors");
    std::printf("  %-13s %-10.1f %-22s %-10.1f %-22s %s\n", r.name, r.simulated,
                spread_text(sim, a, sizeof a), r.measured, spread_text(r.m, b, sizeof b), verdict);
    csv << r.name << "," << r.simulated << "," << r.s.mean << "," << r.s.spread << "," << r.s.count
        << "," << r.realisation.mean << "," << r.realisation.spread << "," << r.realisation.count
        << "," << r.measured << "," << r.m.mean << "," << r.m.spread << "," << r.m.count << "," << d
        << "," << se << ","
        << (std::isfinite(se) ? (std::abs(d) > 2 * se ? "yes" : "no") : "unknown") << "\n";
  }
  for (const auto* f : {&fs_, &fm})
    if (!f->of_mean.found)
      std::printf("  (the %s record's mean signature has no features: %s)\n",
                  f == &fs_ ? "simulated" : "measured", f->of_mean.message.c_str());
  const std::string overlay = (fs::path(out) / "overlay.csv").string();
  {
    std::ofstream o(overlay);
    o << "# per-angle means; the measured one aligned (shifted " << c.shift_deg
      << " deg) and calibrated into the simulated unit\n";
    o << "# units: " << simulated_unit << "\n";
    o << "# simulated: " << simulated_name << "\n# measured: " << command.measured << "\n";
    o << "sensor_angle_deg,simulated_mean,simulated_spread,measured\n";
    for (std::size_t i = 0; i < c.angle_deg.size(); ++i)
      o << c.angle_deg[i] << "," << c.simulated[i] << "," << simulated.spread[i] << ","
        << c.measured[i] << "\n";
  }
  std::printf("  written: %s/features.csv, %s\n", out.c_str(), overlay.c_str());
  if (run_plot_script("plot_signal.py", {"--out", out, "--overlay", overlay}))
    std::printf("  PNG: %s/overlay.png\n", out.c_str());
}

}  // namespace tumbler::coupling::app
