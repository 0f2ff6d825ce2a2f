#include "tumbler/coupling/signal/result_sensors.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "number_text.h"

namespace tumbler::coupling::signal {
namespace {

/// Header values are read back: nine digits.
std::string number(double x) {
  return detail::number(x, 9);
}

/// lifter_<k> or shell_<k> (not /sensors/shell_angle_deg).
bool is_sensor_group(const std::string& g) {
  for (const char* prefix : {"lifter_", "shell_"}) {
    const std::size_t n = std::string(prefix).size();
    if (g.rfind(prefix, 0) == 0 && g.size() > n &&
        g.find_first_not_of("0123456789", n) == std::string::npos)
      return true;
  }
  return false;
}

std::string available(const io::ResultReader& result) {
  std::string list;
  for (const std::string& g : result.children("/sensors"))
    if (is_sensor_group(g))
      list += (list.empty() ? "" : ", ") + g;
  return list;
}

/// What a sensor's name alone means: a lifter's deflection, a shell sensor's radial acceleration.
std::string default_quantity(const std::string& group) {
  return group.rfind("shell_", 0) == 0 ? "acceleration_radial" : "deflection";
}

}  // namespace

ResultSensorSetting result_sensor_setting(const io::ResultReader& result) {
  if (!result.exists("/sensors"))
    throw std::invalid_argument(result.path() +
                                ": no /sensors group (a rigid run records no sensor)");
  for (const char* name : {"mill_diameter_m", "speed_rpm", "full_speed_time_s"})
    if (!result.has_attribute("/sensors", name))
      throw std::invalid_argument(result.path() + ": /sensors has no attribute '" + name +
                                  "' (a result of an older Tumbler, or of a run that stopped "
                                  "before writing its results); run the case again");
  if (!result.exists("/sensors/shell_angle_deg"))
    throw std::invalid_argument(result.path() +
                                ": no /sensors/shell_angle_deg series (a result of an older "
                                "Tumbler); run the case again");
  return {result.attribute("/sensors", "mill_diameter_m"),
          result.attribute("/sensors", "speed_rpm"),
          result.attribute("/sensors", "full_speed_time_s")};
}

std::vector<std::string> expand_sensor_names(const io::ResultReader& result,
                                             const std::vector<std::string>& requested) {
  std::vector<std::string> lifters, groups;
  for (const std::string& g : result.children("/sensors")) {
    if (is_sensor_group(g) && g.rfind("lifter_", 0) == 0)
      lifters.push_back(g);
    if (is_sensor_group(g))
      groups.push_back(g);
  }
  std::sort(lifters.begin(), lifters.end(), [](const std::string& a, const std::string& b) {
    return std::stoul(a.substr(7)) < std::stoul(b.substr(7));
  });
  std::vector<std::string> out;
  for (const std::string& name : requested.empty() ? std::vector<std::string>{"all"} : requested) {
    if (name == "all") {
      for (const std::string& l : lifters)
        out.push_back(l + "/deflection");
      continue;
    }
    const std::string full =
        name.find('/') == std::string::npos ? name + "/" + default_quantity(name) : name;
    const std::string group = full.substr(0, full.find('/'));
    const std::string quantity = full.substr(full.find('/') + 1);
    if (std::find(groups.begin(), groups.end(), group) == groups.end())
      throw std::invalid_argument(
          "--sensor '" + name + "': " + result.path() + " has no " +
          (group.rfind("shell_", 0) == 0 ? "shell sensor" : "sensor lifter") + " '" + group +
          "' (it has: " + available(result) + ")");
    quantity_dimension(quantity, "--sensor '" + name + "'");
    if (!result.exists("/sensors/" + full))
      throw std::invalid_argument("--sensor '" + name + "': " + result.path() +
                                  " has no /sensors/" + full);
    out.push_back(full);
  }
  return out;
}

double load_sign_of(const std::string& quantity, const std::vector<double>& value) {
  if (quantity == "deflection")
    return -1.0;
  if (quantity == "contact_force" || value.empty())
    return 1.0;
  std::vector<double> sorted = value;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  const auto [lo, hi] = std::minmax_element(value.begin(), value.end());
  return *hi - median >= median - *lo ? 1.0 : -1.0;
}

ResultSensor read_result_sensor(const io::ResultReader& result, const std::string& name) {
  ResultSensor s;
  s.name = name;
  const std::string group = "/sensors/" + name.substr(0, name.find('/'));
  s.quantity = name.substr(name.find('/') + 1);
  s.field.time = result.read_vector(group + "/time");
  s.field.value = result.read_vector("/sensors/" + name);
  // A shell sensor keeps its own cadence and its own shell angles; the lifters share theirs.
  s.field.shell_angle_deg =
      result.read_vector(result.exists(group + "/shell_angle_deg") ? group + "/shell_angle_deg"
                                                                   : "/sensors/shell_angle_deg");
  if (!result.has_attribute(group, "sensor_angle_deg"))
    throw std::invalid_argument(result.path() + ": " + group +
                                " has no attribute 'sensor_angle_deg' (a result of an older "
                                "Tumbler); run the case again");
  s.sensor_angle_deg = result.attribute(group, "sensor_angle_deg");
  // Series streamed while the run went on may end a few samples apart: keep the common part.
  const std::size_t n =
      std::min({s.field.time.size(), s.field.value.size(), s.field.shell_angle_deg.size()});
  s.field.time.resize(n);
  s.field.value.resize(n);
  s.field.shell_angle_deg.resize(n);
  s.load_sign = load_sign_of(s.quantity, s.field.value);
  return s;
}

SignalRecord make_signal_record(const ResultSensor& sensor,
                                const ResultSensorSetting& setting,
                                const DaqRecord& daq,
                                const std::string& source) {
  SignalRecord r;
  r.set("format", kSignalFormat);
  r.set("source", source);
  r.set("sensor", sensor.name);
  r.set("quantity", sensor.quantity);
  r.set("units", daq.unit.name);
  r.set("mill_diameter_m", number(setting.mill_diameter_m));
  r.set("speed_rpm", number(setting.speed_rpm));
  r.set("sensor_angle_deg", number(sensor.sensor_angle_deg));
  r.set("angle_zero", kAngleZero);
  r.set("load_sign", number(sensor.load_sign));
  r.set("full_speed_time_s", number(setting.full_speed_time_s));
  std::istringstream lines(daq.description);
  std::string line;
  while (std::getline(lines, line)) {
    const auto colon = line.find(':');
    r.set(line.substr(0, colon), line.substr(colon + 2));
  }
  r.time = daq.time;
  r.revolution = daq.revolution;
  r.shell_angle_deg = daq.shell_angle_deg;
  r.value = daq.value;
  set_sensor_angles(r);
  return r;
}

TurningSamples turning_samples(const ResultSensor& sensor, double from_time, double si_per_unit) {
  TurningSamples t;
  for (std::size_t i = 0; i < sensor.field.time.size(); ++i)
    if (sensor.field.time[i] >= from_time) {
      t.unwrapped_angle_deg.push_back(sensor.sensor_angle_deg + sensor.field.shell_angle_deg[i]);
      t.value.push_back(sensor.field.value[i] / si_per_unit);
    }
  return t;
}

TurningSamples turning_samples(const SignalRecord& record) {
  TurningSamples t;
  t.unwrapped_angle_deg = unwrap_sensor_angle(record.sensor_angle_deg);
  t.value = record.value;
  return t;
}

}  // namespace tumbler::coupling::signal
