// Tumbler - reading a run's HDF5 result file back (the post-processing commands' input).
//
// Opens the file read-only. A run's ".partial" file (one that never finished) is read too: its
// /case status (run_status()) says how far it got. Every error throws std::runtime_error naming the
// file and the dataset or attribute, with HDF5's own description when it has one.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tumbler::coupling::io {

class ResultReader {
 public:
  /// Throws std::runtime_error if the file cannot be opened as HDF5.
  explicit ResultReader(const std::string& path);
  ~ResultReader();
  ResultReader(const ResultReader&) = delete;
  ResultReader& operator=(const ResultReader&) = delete;

  const std::string& path() const { return path_; }
  /// The /case attribute "status" (run_results.h: kRunComplete for a finished run); empty when
  /// the file has none.
  std::string run_status() const;

  bool exists(const std::string& object) const;
  /// Names of the links directly under `group`, in name order; throws if it is not a group.
  std::vector<std::string> children(const std::string& group) const;

  /// A 1-D numeric dataset as float64 (integers converted); throws for other shapes or types.
  std::vector<double> read_vector(const std::string& dataset) const;
  /// A 1-D uint8 dataset's bytes (ResultFile::write_bytes); throws for other types.
  std::vector<unsigned char> read_bytes(const std::string& dataset) const;
  /// The "units" attribute of a dataset; empty when it has none.
  std::string units(const std::string& dataset) const;
  /// A scalar numeric attribute of a group or dataset.
  double attribute(const std::string& object, const std::string& name) const;
  /// A scalar string attribute of a group or dataset.
  std::string text_attribute(const std::string& object, const std::string& name) const;
  bool has_attribute(const std::string& object, const std::string& name) const;

 private:
  [[noreturn]] void fail(const std::string& what,
                         const std::string& object,
                         const std::string& detail) const;
  std::int64_t open_attribute(const std::string& object, const std::string& name) const;
  template <class T>
  std::vector<T> read_1d(const std::string& dataset,
                         std::int64_t mem_type,
                         bool (*accepts)(std::int64_t),
                         const char* kind) const;

  std::string path_;
  std::int64_t file_ = -1;  // hid_t of the open file
};

}  // namespace tumbler::coupling::io
