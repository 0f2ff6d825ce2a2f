// Tumbler - reading a run's HDF5 result file back (see result_reader.h).
#include "tumbler/coupling/io/result_reader.h"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

#include "hdf5_support.h"

namespace tumbler::coupling::io {

using detail::Handle;
using detail::hdf5_error;
using detail::normalize;
using detail::QuietErrors;

ResultReader::ResultReader(const std::string& path) : path_(path) {
  QuietErrors quiet;
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0)
    fail("open", "", hdf5_error());
}

ResultReader::~ResultReader() {
  if (file_ >= 0) {
    QuietErrors quiet;
    H5Fclose(file_);
    H5Eclear2(H5E_DEFAULT);
  }
}

void ResultReader::fail(const std::string& what,
                        const std::string& object,
                        const std::string& detail) const {
  std::string msg = "result file '" + path_ + "': cannot " + what;
  if (!object.empty())
    msg += " '" + object + "'";
  if (!detail.empty())
    msg += ": " + detail;
  throw std::runtime_error(msg);
}

std::string ResultReader::run_status() const {
  return has_attribute("/case", "status") ? text_attribute("/case", "status") : std::string();
}

bool ResultReader::exists(const std::string& object) const {
  QuietErrors quiet;
  return detail::object_exists(file_, normalize(object));
}

namespace {

herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->push_back(name);
  return 0;
}

}  // namespace

std::vector<std::string> ResultReader::children(const std::string& group_in) const {
  QuietErrors quiet;
  const std::string group = normalize(group_in);
  if (!detail::object_exists(file_, group))
    fail("list", group, "no such group");
  Handle g(H5Gopen2(file_, group.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.ok())
    fail("list", group, hdf5_error());
  std::vector<std::string> names;
  if (H5Literate(g.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_name, &names) < 0)
    fail("list", group, hdf5_error());
  std::sort(names.begin(), names.end());
  return names;
}

namespace {

bool numeric(hid_t type) {
  const H5T_class_t cls = H5Tget_class(type);
  return cls == H5T_FLOAT || cls == H5T_INTEGER;
}
bool bytes(hid_t type) {
  return H5Tget_class(type) == H5T_INTEGER && H5Tget_size(type) == 1;
}

}  // namespace

/// The 1-D dataset `dataset_in` read as `mem_type` into T, once `accepts` took its file type
/// (else the error says it is not `kind`).
template <class T>
std::vector<T> ResultReader::read_1d(const std::string& dataset_in,
                                     std::int64_t mem_type,
                                     bool (*accepts)(std::int64_t),
                                     const char* kind) const {
  QuietErrors quiet;
  const std::string dataset = normalize(dataset_in);
  if (!detail::object_exists(file_, dataset))
    fail("read dataset", dataset, "no such dataset");
  Handle d(H5Dopen2(file_, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.ok())
    fail("read dataset", dataset, hdf5_error());
  Handle type(H5Dget_type(d.get()), H5Tclose);
  Handle space(H5Dget_space(d.get()), H5Sclose);
  if (!type.ok() || !space.ok())
    fail("read dataset", dataset, hdf5_error());
  if (!accepts(type.get()) || H5Sget_simple_extent_ndims(space.get()) != 1)
    fail("read dataset", dataset, std::string("it is not a 1-D ") + kind + " dataset");
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space.get(), &n, nullptr);
  std::vector<T> values(n);
  if (n > 0 && H5Dread(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    fail("read dataset", dataset, hdf5_error());
  return values;
}

std::vector<double> ResultReader::read_vector(const std::string& dataset) const {
  return read_1d<double>(dataset, H5T_NATIVE_DOUBLE, numeric, "numeric");
}

std::vector<unsigned char> ResultReader::read_bytes(const std::string& dataset) const {
  return read_1d<unsigned char>(dataset, H5T_NATIVE_UCHAR, bytes, "byte");
}

namespace {

/// Reads one variable-length string (an attribute) with `read`, freeing HDF5's copy.
template <class Read>
bool read_string(Read read, std::string& out) {
  Handle mem(detail::string_type(), H5Tclose);
  char* text = nullptr;
  if (!mem.ok() || read(mem.get(), &text) < 0)
    return false;
  out = text ? text : "";
  if (text)
    H5free_memory(text);
  return true;
}

}  // namespace

bool ResultReader::has_attribute(const std::string& object_in, const std::string& name) const {
  QuietErrors quiet;
  const std::string object = normalize(object_in);
  if (!detail::object_exists(file_, object))
    return false;
  const htri_t e = H5Aexists_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT);
  H5Eclear2(H5E_DEFAULT);
  return e > 0;
}

std::int64_t ResultReader::open_attribute(const std::string& object_in,
                                          const std::string& name) const {
  const std::string object = normalize(object_in);
  if (!has_attribute(object, name))
    fail("read attribute '" + name + "' of", object, "no such attribute");
  const hid_t a = H5Aopen_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0)
    fail("read attribute '" + name + "' of", object, hdf5_error());
  return a;
}

double ResultReader::attribute(const std::string& object, const std::string& name) const {
  QuietErrors quiet;
  Handle a(open_attribute(object, name), H5Aclose);
  Handle type(H5Aget_type(a.get()), H5Tclose);
  const H5T_class_t cls = type.ok() ? H5Tget_class(type.get()) : H5T_NO_CLASS;
  if (cls != H5T_FLOAT && cls != H5T_INTEGER)
    fail("read attribute '" + name + "' of", normalize(object), "it is not numeric");
  double value = 0;
  if (H5Aread(a.get(), H5T_NATIVE_DOUBLE, &value) < 0)
    fail("read attribute '" + name + "' of", normalize(object), hdf5_error());
  return value;
}

std::string ResultReader::text_attribute(const std::string& object, const std::string& name) const {
  QuietErrors quiet;
  Handle a(open_attribute(object, name), H5Aclose);
  Handle type(H5Aget_type(a.get()), H5Tclose);
  if (!type.ok() || H5Tget_class(type.get()) != H5T_STRING || !H5Tis_variable_str(type.get()))
    fail("read attribute '" + name + "' of", normalize(object),
         "it is not a variable-length string");
  std::string out;
  if (!read_string([&](hid_t mem, char** text) { return H5Aread(a.get(), mem, text); }, out))
    fail("read attribute '" + name + "' of", normalize(object), hdf5_error());
  return out;
}

std::string ResultReader::units(const std::string& dataset) const {
  return has_attribute(dataset, "units") ? text_attribute(dataset, "units") : std::string();
}

}  // namespace tumbler::coupling::io
