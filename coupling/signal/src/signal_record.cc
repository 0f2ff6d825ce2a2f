#include "tumbler/coupling/signal/signal_record.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "tumbler/coupling/signal/signal_units.h"
#include "tumbler/meshes/angle_convention.h"

namespace tumbler::coupling::signal {
namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos)
    return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

std::string lower(std::string s) {
  for (char& c : s)
    c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ','))
    out.push_back(trim(field));
  if (!line.empty() && line.back() == ',')
    out.push_back("");
  return out;
}

}  // namespace

std::string SignalRecord::get(const std::string& key) const {
  for (const auto& [k, v] : header)
    if (k == key)
      return v;
  return "";
}

double SignalRecord::number(const std::string& key) const {
  const std::string v = get(key);
  if (v.empty())
    return std::numeric_limits<double>::quiet_NaN();
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || trim(v.substr(used)) != "")
    throw std::invalid_argument("header entry '" + key + "': '" + v + "' is not a number");
  return x;
}

void SignalRecord::set(const std::string& key, const std::string& value) {
  for (auto& [k, v] : header)
    if (k == key) {
      v = value;
      return;
    }
  header.emplace_back(key, value);
}

void set_sensor_angles(SignalRecord& r) {
  const double at_zero = r.number("sensor_angle_deg");
  if (!std::isfinite(at_zero))
    throw std::invalid_argument(
        "the header has no sensor_angle_deg (the sensor's angle at shell "
        "angle 0): the sensor's angle is unknown");
  r.sensor_angle_deg.resize(r.shell_angle_deg.size());
  for (std::size_t i = 0; i < r.shell_angle_deg.size(); ++i)
    r.sensor_angle_deg[i] = meshes::wrap_degrees(at_zero + r.shell_angle_deg[i]);
}

void write_signal_csv(const std::string& path, const SignalRecord& r) {
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial);
    if (!out)
      throw std::runtime_error("cannot write '" + partial + "'");
    for (const auto& [k, v] : r.header) {
      // A multi-line value (the DAQ's description) becomes one header line per line.
      std::istringstream lines(v);
      std::string line;
      while (std::getline(lines, line))
        out << "# " << k << ": " << line << "\n";
    }
    out << "time_s,revolution,shell_angle_deg,value\n";
    char row[160];
    for (std::size_t i = 0; i < r.time.size(); ++i) {
      std::snprintf(row, sizeof row, "%.9g,%.0f,%.6f,%.9g\n", r.time[i], r.revolution[i],
                    r.shell_angle_deg[i], r.value[i]);
      out << row;
    }
    out.flush();
    if (!out)
      throw std::runtime_error("cannot write '" + partial + "'");
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename '" + partial + "' to '" + path + "'");
}

SignalRecord read_signal_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw std::invalid_argument(path + ": cannot open the file");
  auto fail = [&path](std::size_t line, const std::string& why) -> std::invalid_argument {
    return std::invalid_argument(path + (line ? ":" + std::to_string(line) : std::string()) + ": " +
                                 why);
  };
  SignalRecord r;
  std::string line;
  std::size_t line_no = 0, header_line = 0;
  std::map<std::string, std::size_t> column;
  std::size_t width = 0;
  std::vector<std::vector<double>> data;
  std::vector<std::size_t> row_line;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty())
      continue;
    if (t[0] == '#') {
      const std::string body = trim(t.substr(1));
      const auto colon = body.find(':');
      if (colon != std::string::npos && header_line == 0) {
        const std::string key = trim(body.substr(0, colon)), value = trim(body.substr(colon + 1));
        const std::string had = r.get(key);
        r.set(key, had.empty() ? value : had + "\n" + value);
      }
      continue;
    }
    if (header_line == 0) {
      header_line = line_no;
      const std::vector<std::string> names = split_commas(t);
      width = names.size();
      for (std::size_t c = 0; c < names.size(); ++c)
        column[lower(names[c])] = c;
      continue;
    }
    const std::vector<std::string> fields = split_commas(t);
    if (fields.size() != width)
      throw fail(line_no, "a row of " + std::to_string(fields.size()) +
                              " fields; the column header (line " + std::to_string(header_line) +
                              ") has " + std::to_string(width));
    std::vector<double> row(width);
    for (std::size_t c = 0; c < width; ++c) {
      std::size_t used = 0;
      try {
        row[c] = std::stod(fields[c], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != fields[c].size())
        throw fail(line_no,
                   "field " + std::to_string(c + 1) + " '" + fields[c] + "' is not a number");
      if (!std::isfinite(row[c]))
        throw fail(line_no, "field " + std::to_string(c + 1) + " is " + fields[c] +
                                " (a record must be finite: drop or fill the sample)");
    }
    data.push_back(std::move(row));
    row_line.push_back(line_no);
  }
  if (header_line == 0)
    throw fail(0, "no column header row (e.g. time_s,revolution,shell_angle_deg,value)");
  auto has = [&column](const char* name) { return column.count(name) > 0; };
  auto col = [&](const char* name) {
    std::vector<double> v;
    for (const auto& row : data)
      v.push_back(row[column.at(name)]);
    return v;
  };
  if (!has("value"))
    throw fail(header_line, "no 'value' column");
  if (r.get("units").empty())
    throw fail(0, "no '# units: ...' header line (the record's unit)");
  try {
    unit_named(r.get("units"), "units");
  } catch (const std::invalid_argument& e) {
    throw fail(0, e.what());
  }
  if (has("time_s"))
    r.time = col("time_s");
  else if (has("time"))
    r.time = col("time");
  for (std::size_t i = 1; i < r.time.size(); ++i)
    if (!(r.time[i] > r.time[i - 1]))
      throw fail(row_line[i], "time does not increase");
  r.value = col("value");

  const bool lifter_angle = has("lifter_angle_deg"), shell_angle = has("shell_angle_deg");
  const std::vector<double> revolution =
      has("revolution") ? col("revolution") : std::vector<double>();
  try {
    if (lifter_angle || shell_angle) {
      std::vector<double> angle = col(lifter_angle ? "lifter_angle_deg" : "shell_angle_deg");
      for (double& a : angle)
        a = meshes::wrap_degrees(a);
      if (lifter_angle)
        r.sensor_angle_deg = angle;
      else
        r.shell_angle_deg = angle;
      if (!revolution.empty()) {
        r.revolution = revolution;
      } else {
        double rev = 0;
        for (std::size_t i = 0; i < angle.size(); ++i) {
          if (i > 0 && angle[i] < angle[i - 1] - 180.0)
            ++rev;
          r.revolution.push_back(rev);
        }
      }
      if (shell_angle && !lifter_angle)
        set_sensor_angles(r);
    } else if (has("trigger")) {
      if (r.time.empty())
        throw fail(header_line, "a 'trigger' column needs a 'time_s' column");
      const std::vector<double> trigger = col("trigger");
      std::vector<double> edge;
      for (std::size_t i = 1; i < trigger.size(); ++i)
        if (trigger[i] > 0.5 && trigger[i - 1] <= 0.5)
          edge.push_back(r.time[i]);
      if (edge.size() < 2)
        throw fail(0, "the trigger column has " + std::to_string(edge.size()) +
                          " rising edges (> 0.5); the angle needs two or more, one per revolution");
      SignalRecord kept;
      kept.header = r.header;
      std::size_t e = 0;
      for (std::size_t i = 0; i < r.time.size(); ++i) {
        const double t = r.time[i];
        if (t < edge.front() || t >= edge.back())
          continue;
        while (t >= edge[e + 1])
          ++e;
        kept.time.push_back(t);
        kept.value.push_back(r.value[i]);
        kept.revolution.push_back(double(e));
        kept.shell_angle_deg.push_back(360.0 * (t - edge[e]) / (edge[e + 1] - edge[e]));
      }
      r = std::move(kept);
      set_sensor_angles(r);
    } else {
      throw fail(header_line,
                 "no angle: give a 'lifter_angle_deg' column, a 'shell_angle_deg' column (and "
                 "'# sensor_angle_deg: ...'), or 'time_s' and 'trigger' columns");
    }
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    if (what.rfind(path, 0) == 0)
      throw;
    throw fail(0, what);
  }
  if (r.shell_angle_deg.empty()) {
    // A record given by the sensor's own angle: its shell angle is that minus the sensor's
    // angle at shell angle 0, when the header says it, else the sensor's angle itself.
    const double at_zero = r.number("sensor_angle_deg");
    for (double a : r.sensor_angle_deg)
      r.shell_angle_deg.push_back(
          meshes::wrap_degrees(a - (std::isfinite(at_zero) ? at_zero : 0.0)));
  }
  // One whole revolution at least: the angles seen must cover the circle.
  std::vector<bool> seen(36, false);
  for (double a : r.sensor_angle_deg)
    seen[std::min(35, int(a / 10.0))] = true;
  if (data.empty() || std::count(seen.begin(), seen.end(), false) > 0)
    throw fail(0, "too short: " + std::to_string(data.size()) +
                      " samples that do not cover one whole revolution (every 10-degree sector "
                      "of the sensor's angle)");
  return r;
}

}  // namespace tumbler::coupling::signal
