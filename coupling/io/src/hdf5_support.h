// Tumbler - what the result file's writer and reader share: HDF5 handles that close
// themselves, quiet error printing, the error stack in one line, object-path normalisation and
// the string type. Private to coupling/io.
#pragma once

#include <hdf5.h>

#include <string>

namespace tumbler::coupling::io::detail {

/// Owns one HDF5 identifier and closes it with the matching H5?close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  ~Handle() { reset(); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }
  void reset() {
    if (id_ >= 0)
      closer_(id_);
    id_ = -1;
  }

 private:
  hid_t id_;
  Closer closer_;
};

/// Switches HDF5's automatic error printing off for the duration of one call and restores
/// whatever handler was installed before.
class QuietErrors {
 public:
  QuietErrors();
  ~QuietErrors();
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

/// The current HDF5 error stack in one line; clears the stack.
std::string hdf5_error();

/// "/a//b/" -> "/a/b"; "a" -> "/a"; "" or "/" -> "/".
std::string normalize(const std::string& object);

/// A variable-length UTF-8 string type (close it with H5Tclose); -1 on failure.
hid_t string_type();

/// Whether every link of the absolute path `object` exists in `file` (H5Lexists needs each
/// intermediate link: tested prefix by prefix). Clears the error stack.
bool object_exists(hid_t file, const std::string& object);

}  // namespace tumbler::coupling::io::detail
