#include "tumbler/coupling/signal/lifter_passages.h"

namespace tumbler::coupling::signal {

PassageProfiles lifter_deflection_passages(const analysis::LinerSensors& sensors,
                                           double from_time) {
  const std::vector<double>& shell = sensors.shell_angle_deg();
  std::vector<TurningSamples> records;
  for (const analysis::LifterRecord& r : sensors.lifters()) {
    TurningSamples t;
    for (std::size_t i = 0; i < r.time.size() && i < shell.size(); ++i)
      if (r.time[i] >= from_time) {
        t.unwrapped_angle_deg.push_back(r.frame.sensor_angle_deg + shell[i]);
        t.value.push_back(r.deflection[i]);
      }
    records.push_back(std::move(t));
  }
  return passage_profiles(records, 0);
}

RecordFeatures lifter_passage_features(const analysis::LinerSensors& sensors, double from_time) {
  return record_features(lifter_deflection_passages(sensors, from_time), -1.0);
}

void write_passage_features(io::ResultFile& result, const RecordFeatures& f, std::size_t lifters) {
  const std::string g = "/sensors/passages";
  result.set_attribute(g, "passages", double(f.passages));
  result.set_attribute(g, "lifters", double(lifters));
  result.set_attribute(g, "signal",
                       std::string("-deflection, every sensor lifter's complete passages at "
                                   "full speed"));
  result.set_attribute(g, "found", f.of_mean.found ? 1.0 : 0.0);
  result.set_attribute(g, "message", f.of_mean.message);
  const std::pair<const char*, std::pair<double, const FeatureSpread*>> features[] = {
      {"toe_deg", {f.of_mean.toe_deg, &f.toe}},
      {"shoulder_deg", {f.of_mean.shoulder_deg, &f.shoulder}},
      {"largest_peak_deg", {f.of_mean.largest_peak_deg, &f.largest_peak}},
      {"peak_spacing_deg", {f.of_mean.peak_spacing_deg, &f.peak_spacing}}};
  for (const auto& [name, value] : features) {
    const std::string n = name;
    result.set_attribute(g, n, value.first);
    result.set_attribute(g, n + "_mean", value.second->mean);
    result.set_attribute(g, n + "_spread", value.second->spread);
    result.set_attribute(g, n + "_count", double(value.second->count));
  }
}

}  // namespace tumbler::coupling::signal
