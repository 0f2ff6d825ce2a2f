#pragma once
// The labels every benchmark JSON line carries, so that two rates are compared only where the
// build and the machine are the same: the build (type, host code, precision, compiler; set by
// CMake as TUMBLER_BUILD_LABEL) and the host's processor model.

#include <fstream>
#include <string>

#ifndef TUMBLER_BUILD_LABEL
#define TUMBLER_BUILD_LABEL "unknown build"
#endif

namespace tumbler::benchmark {

inline const char* build_label() {
  return TUMBLER_BUILD_LABEL;
}

/// The processor model of this host, from /proc/cpuinfo ("unknown processor" where there is none).
inline std::string host_processor() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos)
        return line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  return "unknown processor";
}

}  // namespace tumbler::benchmark
