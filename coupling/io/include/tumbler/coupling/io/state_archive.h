#pragma once
/// @file state_archive.h
/// A state's members named once for writing and reading a checkpoint: each stateful class has a
/// member `template <class Archive> void archive(Archive& a)` that shows the archive every member
/// (a.number, a.integer, a.numbers, a.plain, a.group); ArchiveOut writes them to a
/// ResultFile, ArchiveIn reads them back from a ResultReader into the same members. Plain data is
/// stored as the program lays it out (checkpoint_file.h says where a checkpoint resumes).

#include <algorithm>
#include <array>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "tumbler/coupling/io/result_file.h"
#include "tumbler/coupling/io/result_reader.h"

namespace tumbler::coupling::io {

/// Where an archive stands in the file: the group its members go to.
class ArchiveGroups {
 public:
  /// The members f shows, inside the group `name`.
  template <class F>
  void group(const std::string& name, F f) {
    prefix_ += name + "/";
    f();
    prefix_.erase(prefix_.find_last_of('/', prefix_.size() - 2) + 1);
  }

 protected:
  std::string at(const std::string& name) const { return prefix_ + name; }

 private:
  std::string prefix_ = "/";
};

/// Writes each member it is shown under the group it is in (ArchiveIn reads them back): one
/// `archive` function per state names every member once for both.
class ArchiveOut : public ArchiveGroups {
 public:
  explicit ArchiveOut(ResultFile& f) : f_(f) {}
  static constexpr bool reading = false;
  void number(const std::string& name, double& v) {
    f_.write_vector(at(name), std::vector<double>{v});
  }
  template <class T>
  void integer(const std::string& name, T& v) {
    static_assert(std::is_integral_v<T>);
    f_.write_vector(at(name), std::vector<long long>{static_cast<long long>(v)});
  }
  void numbers(const std::string& name, std::vector<double>& v) { f_.write_vector(at(name), v); }
  template <class T>
  void plain(const std::string& name, std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    f_.write_bytes(at(name), v.data(), v.size() * sizeof(T));
  }
  template <class T, std::size_t N>
  void plain(const std::string& name, std::array<T, N>& v) {
    std::vector<T> all(v.begin(), v.end());
    plain(name, all);
  }

 private:
  ResultFile& f_;
};

class ArchiveIn : public ArchiveGroups {
 public:
  explicit ArchiveIn(const ResultReader& r) : r_(r) {}
  static constexpr bool reading = true;
  void number(const std::string& name, double& v) { v = one(name); }
  template <class T>
  void integer(const std::string& name, T& v) {
    v = static_cast<T>(one(name));
  }
  void numbers(const std::string& name, std::vector<double>& v) { v = r_.read_vector(at(name)); }
  template <class T>
  void plain(const std::string& name, std::vector<T>& v) {
    const std::vector<unsigned char> bytes = r_.read_bytes(at(name));
    if (bytes.size() % sizeof(T) != 0)
      bad(name, std::to_string(bytes.size()) + " bytes, not a whole number of " +
                    std::to_string(sizeof(T)) + "-byte items");
    v.resize(bytes.size() / sizeof(T));
    if (!bytes.empty())
      std::memcpy(static_cast<void*>(v.data()), bytes.data(), bytes.size());
  }
  template <class T, std::size_t N>
  void plain(const std::string& name, std::array<T, N>& v) {
    std::vector<T> all;
    plain(name, all);
    if (all.size() != N)
      bad(name, std::to_string(all.size()) + " values for " + std::to_string(N));
    std::copy(all.begin(), all.end(), v.begin());
  }

 private:
  double one(const std::string& name) const {
    const std::vector<double> v = r_.read_vector(at(name));
    if (v.size() != 1)
      bad(name, std::to_string(v.size()) + " values for one");
    return v[0];
  }
  [[noreturn]] void bad(const std::string& name, const std::string& why) const {
    throw std::runtime_error(r_.path() + ": checkpoint dataset " + at(name) + ": " + why);
  }
  const ResultReader& r_;
};

}  // namespace tumbler::coupling::io
