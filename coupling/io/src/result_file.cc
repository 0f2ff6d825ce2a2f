// Tumbler - the HDF5 result file of a run (see result_file.h).
#include "tumbler/coupling/io/result_file.h"

#include <fcntl.h>
#include <hdf5.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "hdf5_support.h"

namespace tumbler::coupling::io {

static_assert(std::is_same<hid_t, std::int64_t>::value,
              "result_file.h stores hid_t as std::int64_t");
static_assert(sizeof(hsize_t) == sizeof(unsigned long long), "hsize_t size");

using detail::Handle;
using detail::hdf5_error;
using detail::normalize;
using detail::QuietErrors;
using detail::string_type;

namespace {

hid_t intermediate_lcpl() {
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  if (lcpl < 0)
    return lcpl;
  if (H5Pset_create_intermediate_group(lcpl, 1) < 0) {
    H5Pclose(lcpl);
    return -1;
  }
  return lcpl;
}

// Chunk length of appendable series: 4096 doubles = 32 KiB.
constexpr hsize_t kSeriesChunk = 4096;

}  // namespace

ResultFile::ResultFile(const std::string& path) : ResultFile(path, EarlierFile::remove) {}

ResultFile::ResultFile(const std::string& path, EarlierFile earlier)
    : path_(path), partial_(path + ".partial") {
  if (path.empty())
    throw std::runtime_error("ResultFile: empty file name");
  QuietErrors quiet;
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (!fapl.ok() || H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG) < 0) {
    fail("create", "", hdf5_error());
  }
  file_ = H5Fcreate(partial_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
  if (file_ < 0)
    fail("create", "", hdf5_error());
  // A complete-looking file from an earlier run must not survive next to
  // this run's .partial file.
  struct stat st {};
  if (::stat(path_.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    H5Fclose(file_);
    file_ = -1;
    std::remove(partial_.c_str());
    fail("use", path_, "it is a directory");
  }
  if (earlier == EarlierFile::remove && std::remove(path_.c_str()) != 0 && errno != ENOENT) {
    const std::string why = std::strerror(errno);
    H5Fclose(file_);
    file_ = -1;
    fail("remove the earlier file at", path_, why);
  }
}

ResultFile::~ResultFile() {
  if (file_ >= 0) {
    QuietErrors quiet;
    H5Fclose(file_);
    H5Eclear2(H5E_DEFAULT);
    file_ = -1;
  }
}

const std::string& ResultFile::path() const {
  return path_;
}
const std::string& ResultFile::partial_path() const {
  return partial_;
}
bool ResultFile::finalized() const {
  return finalized_;
}

void ResultFile::fail(const std::string& what,
                      const std::string& object,
                      const std::string& detail) const {
  std::string msg = "ResultFile '" + partial_ + "': cannot " + what;
  if (!object.empty())
    msg += " '" + object + "'";
  if (!detail.empty())
    msg += ": " + detail;
  throw std::runtime_error(msg);
}

void ResultFile::require_open(const std::string& what) const {
  if (finalized_) {
    throw std::runtime_error("ResultFile '" + path_ + "': " + what + " after finalize()");
  }
  if (file_ < 0) {
    throw std::runtime_error("ResultFile '" + partial_ + "': " + what +
                             " on a file that is not open");
  }
}

bool ResultFile::exists(const std::string& object) const {
  return detail::object_exists(file_, object);
}

void ResultFile::write_units(std::int64_t object_id,
                             const std::string& dataset,
                             const std::string& units) {
  if (units.empty())
    return;
  Handle type(string_type(), H5Tclose);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  if (!type.ok() || !space.ok())
    fail("write attribute 'units' of", dataset, hdf5_error());
  Handle attr(H5Acreate2(object_id, "units", type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose);
  const char* text = units.c_str();
  if (!attr.ok() || H5Awrite(attr.get(), type.get(), &text) < 0) {
    fail("write attribute 'units' of", dataset, hdf5_error());
  }
}

void ResultFile::write_array(const std::string& dataset_in,
                             int rank,
                             const unsigned long long* dims,
                             std::int64_t file_type,
                             std::int64_t mem_type,
                             const void* data,
                             const std::string& units) {
  const std::string dataset = normalize(dataset_in);
  require_open("write dataset '" + dataset + "'");
  if (dataset == "/")
    fail("write dataset", dataset_in, "empty dataset name");
  if (exists(dataset))
    fail("write dataset", dataset, "it already exists");
  hsize_t hdims[2] = {0, 0};
  hsize_t count = 1;
  for (int i = 0; i < rank; ++i) {
    hdims[i] = dims[i];
    count *= dims[i];
  }
  Handle space(H5Screate_simple(rank, hdims, nullptr), H5Sclose);
  Handle lcpl(intermediate_lcpl(), H5Pclose);
  if (!space.ok() || !lcpl.ok())
    fail("write dataset", dataset, hdf5_error());
  Handle dset(H5Dcreate2(file_, dataset.c_str(), file_type, space.get(), lcpl.get(), H5P_DEFAULT,
                         H5P_DEFAULT),
              H5Dclose);
  if (!dset.ok())
    fail("create dataset", dataset, hdf5_error());
  if (count > 0 && H5Dwrite(dset.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
    fail("write dataset", dataset, hdf5_error());
  }
  write_units(dset.get(), dataset, units);
}

void ResultFile::write_text(const std::string& dataset_in, const std::string& text) {
  QuietErrors quiet;
  const std::string dataset = normalize(dataset_in);
  require_open("write dataset '" + dataset + "'");
  if (dataset == "/")
    fail("write dataset", dataset_in, "empty dataset name");
  if (exists(dataset))
    fail("write dataset", dataset, "it already exists");
  Handle type(string_type(), H5Tclose);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle lcpl(intermediate_lcpl(), H5Pclose);
  if (!type.ok() || !space.ok() || !lcpl.ok())
    fail("write dataset", dataset, hdf5_error());
  Handle dset(H5Dcreate2(file_, dataset.c_str(), type.get(), space.get(), lcpl.get(), H5P_DEFAULT,
                         H5P_DEFAULT),
              H5Dclose);
  if (!dset.ok())
    fail("create dataset", dataset, hdf5_error());
  const char* p = text.c_str();
  if (H5Dwrite(dset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &p) < 0) {
    fail("write dataset", dataset, hdf5_error());
  }
}

void ResultFile::write_vector(const std::string& dataset,
                              const std::vector<double>& values,
                              const std::string& units) {
  QuietErrors quiet;
  const unsigned long long dims[1] = {values.size()};
  write_array(dataset, 1, dims, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values.data(), units);
}

void ResultFile::write_vector(const std::string& dataset,
                              const std::vector<long long>& values,
                              const std::string& units) {
  QuietErrors quiet;
  const unsigned long long dims[1] = {values.size()};
  write_array(dataset, 1, dims, H5T_STD_I64LE, H5T_NATIVE_LLONG, values.data(), units);
}

void ResultFile::write_bytes(const std::string& dataset, const void* data, std::size_t size) {
  QuietErrors quiet;
  const unsigned long long dims[1] = {size};
  write_array(dataset, 1, dims, H5T_STD_U8LE, H5T_NATIVE_UCHAR, data, "");
}

void ResultFile::write_matrix(const std::string& dataset,
                              std::size_t rows,
                              std::size_t cols,
                              const std::vector<double>& row_major,
                              const std::string& units) {
  QuietErrors quiet;
  if (row_major.size() != rows * cols) {
    fail("write dataset", normalize(dataset),
         "matrix of " + std::to_string(rows) + " x " + std::to_string(cols) + " given " +
             std::to_string(row_major.size()) + " values");
  }
  const unsigned long long dims[2] = {rows, cols};
  write_array(dataset, 2, dims, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, row_major.data(), units);
}

namespace {

// Opens `object`, creating it (and its parents) as a group when missing.
hid_t open_or_create(hid_t file, const std::string& object, bool present) {
  if (present)
    return H5Oopen(file, object.c_str(), H5P_DEFAULT);
  Handle lcpl(intermediate_lcpl(), H5Pclose);
  if (!lcpl.ok())
    return -1;
  return H5Gcreate2(file, object.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT);
}

}  // namespace

void ResultFile::write_scalar_attribute(const std::string& object_in,
                                        const std::string& name,
                                        std::int64_t file_type,
                                        std::int64_t memory_type,
                                        const void* value) {
  const std::string object = normalize(object_in);
  const std::string what = "attribute '" + name + "' of";
  require_open("set " + what + " '" + object + "'");
  if (name.empty())
    fail("set attribute of", object, "empty attribute name");
  Handle obj(open_or_create(file_, object, exists(object)), H5Oclose);
  if (!obj.ok())
    fail("open or create", object, hdf5_error());
  const htri_t had = H5Aexists(obj.get(), name.c_str());
  if (had < 0 || (had > 0 && H5Adelete(obj.get(), name.c_str()) < 0)) {
    fail("replace " + what, object, hdf5_error());
  }
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  if (!space.ok())
    fail("set " + what, object, hdf5_error());
  Handle attr(H5Acreate2(obj.get(), name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose);
  if (!attr.ok() || H5Awrite(attr.get(), memory_type, value) < 0) {
    fail("set " + what, object, hdf5_error());
  }
}

void ResultFile::set_attribute(const std::string& object, const std::string& name, double value) {
  QuietErrors quiet;
  write_scalar_attribute(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}

void ResultFile::set_attribute(const std::string& object,
                               const std::string& name,
                               const std::string& value) {
  QuietErrors quiet;
  Handle type(string_type(), H5Tclose);
  if (!type.ok())
    fail("set attribute '" + name + "' of", normalize(object), hdf5_error());
  const char* p = value.c_str();
  write_scalar_attribute(object, name, type.get(), type.get(), &p);
}

void ResultFile::append(const std::string& dataset_in,
                        const std::vector<double>& values,
                        const std::string& units) {
  QuietErrors quiet;
  const std::string dataset = normalize(dataset_in);
  require_open("append to '" + dataset + "'");
  if (dataset == "/")
    fail("append to", dataset_in, "empty dataset name");

  if (!exists(dataset)) {
    const hsize_t zero[1] = {0};
    const hsize_t unlimited[1] = {H5S_UNLIMITED};
    const hsize_t chunk[1] = {kSeriesChunk};
    Handle space(H5Screate_simple(1, zero, unlimited), H5Sclose);
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    Handle lcpl(intermediate_lcpl(), H5Pclose);
    if (!space.ok() || !dcpl.ok() || !lcpl.ok() || H5Pset_chunk(dcpl.get(), 1, chunk) < 0) {
      fail("create series", dataset, hdf5_error());
    }
    const hid_t id = H5Dcreate2(file_, dataset.c_str(), H5T_IEEE_F64LE, space.get(), lcpl.get(),
                                dcpl.get(), H5P_DEFAULT);
    if (id < 0)
      fail("create series", dataset, hdf5_error());
    Handle created(id, H5Dclose);
    write_units(id, dataset, units);
  }

  Handle dset(H5Dopen2(file_, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dset.ok())
    fail("open series", dataset, hdf5_error());
  Handle ftype(H5Dget_type(dset.get()), H5Tclose);
  Handle fspace(H5Dget_space(dset.get()), H5Sclose);
  if (!ftype.ok() || !fspace.ok())
    fail("open series", dataset, hdf5_error());
  hsize_t cur[1] = {0};
  hsize_t max[1] = {0};
  if (H5Tget_class(ftype.get()) != H5T_FLOAT || H5Tget_size(ftype.get()) != 8 ||
      H5Sget_simple_extent_ndims(fspace.get()) != 1 ||
      H5Sget_simple_extent_dims(fspace.get(), cur, max) < 0 || max[0] != H5S_UNLIMITED) {
    H5Eclear2(H5E_DEFAULT);
    fail("append to", dataset, "it exists and is not an appendable 1-D float64 series");
  }
  fspace.reset();

  if (!values.empty()) {
    const hsize_t start[1] = {cur[0]};
    const hsize_t count[1] = {values.size()};
    const hsize_t total[1] = {cur[0] + values.size()};
    if (H5Dset_extent(dset.get(), total) < 0)
      fail("extend series", dataset, hdf5_error());
    Handle space(H5Dget_space(dset.get()), H5Sclose);
    Handle mspace(H5Screate_simple(1, count, nullptr), H5Sclose);
    if (!space.ok() || !mspace.ok() ||
        H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr) < 0 ||
        H5Dwrite(dset.get(), H5T_NATIVE_DOUBLE, mspace.get(), space.get(), H5P_DEFAULT,
                 values.data()) < 0) {
      fail("append to", dataset, hdf5_error());
    }
  }
  dset.reset();
  if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0)
    fail("flush after appending to", dataset, hdf5_error());
}

void ResultFile::flush() {
  QuietErrors quiet;
  require_open("flush");
  if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0)
    fail("flush", "", hdf5_error());
}

std::string ResultFile::finalize() {
  if (finalized_)
    return path_;
  QuietErrors quiet;
  require_open("finalize");
  const hid_t file = file_;
  file_ = -1;  // whatever happens, the handle is gone
  if (H5Fclose(file) < 0)
    fail("close", "", hdf5_error());

  // Data on disk before the name appears.
  const int fd = ::open(partial_.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
  if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
    fail("rename it to", path_, std::strerror(errno));
  }
  // Make the rename itself durable.
  const std::size_t slash = path_.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : path_.substr(0, slash + 1);
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  finalized_ = true;
  return path_;
}

}  // namespace tumbler::coupling::io
