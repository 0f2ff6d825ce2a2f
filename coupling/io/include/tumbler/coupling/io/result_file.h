// Tumbler - the HDF5 result file of a run.
//
// A run writes exactly one HDF5 file. It is built under the name
// `path + ".partial"` and only renamed to `path` by finalize(), so a run that
// crashes, is killed or throws never leaves a file that looks complete: the
// .partial file stays behind (with every appended time series flushed up to
// the last append) for post-mortem inspection.
//
// The HDF5 library used is the OpenMPI build, but the file is opened with the
// default (POSIX) driver: one process (rank 0) writes it. MPI need not be
// initialised. If MPI is used, destroy or finalize the ResultFile before
// MPI_Finalize (parallel HDF5 closes itself at MPI_Finalize).
//
// Not thread-safe: use one ResultFile from one thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace tumbler::coupling::io {

class ResultFile {
 public:
  /// Creates `path + ".partial"` (truncating); nothing exists at `path` until
  /// finalize(): a file left at `path` by an earlier run is removed once the
  /// .partial file has been created, so it cannot be mistaken for this run's.
  /// Throws std::runtime_error if the file cannot be created.
  explicit ResultFile(const std::string& path);
  /// As above, but with EarlierFile::keep a file at `path` stays until finalize() replaces it
  /// (a checkpoint: the last complete one survives while the next is written).
  enum class EarlierFile { remove, keep };
  ResultFile(const std::string& path, EarlierFile earlier);
  /// If finalize() was not called: closes the file and leaves only the
  /// .partial file (never renames). Never throws.
  ~ResultFile();
  ResultFile(const ResultFile&) = delete;
  ResultFile& operator=(const ResultFile&) = delete;

  // Dataset and object paths are absolute HDF5 paths ("/time_series/power");
  // a missing leading '/' is added. Intermediate groups are created as
  // needed. Writing a dataset (or creating a series) whose path already
  // exists throws. Every error throws std::runtime_error naming the file and
  // the dataset / object, with HDF5's own description when it has one.

  /// Scalar variable-length UTF-8 string dataset.
  void write_text(const std::string& dataset, const std::string& text);
  /// 1-D float64 dataset; `units` becomes the string attribute "units" when
  /// non-empty. An empty vector gives a dataset of extent 0.
  void write_vector(const std::string& dataset,
                    const std::vector<double>& values,
                    const std::string& units = "");
  /// 1-D int64 dataset; `units` as above.
  void write_vector(const std::string& dataset,
                    const std::vector<long long>& values,
                    const std::string& units = "");
  /// 1-D uint8 dataset of `size` bytes (plain data of the program's own layout: checkpoints).
  void write_bytes(const std::string& dataset, const void* data, std::size_t size);
  /// 2-D float64 dataset of shape (rows, cols) from row-major data;
  /// row_major.size() must be rows * cols.
  void write_matrix(const std::string& dataset,
                    std::size_t rows,
                    std::size_t cols,
                    const std::vector<double>& row_major,
                    const std::string& units = "");

  /// Scalar attribute on a group or dataset ("/" is the root group). When
  /// `object` does not exist it is created as a group (with intermediate
  /// groups). An attribute of the same name is replaced.
  void set_attribute(const std::string& object, const std::string& name, double value);
  /// Variable-length UTF-8 string attribute; otherwise as above.
  void set_attribute(const std::string& object, const std::string& name, const std::string& value);

  /// Appendable 1-D float64 time series (chunked, unlimited extent): creates
  /// the dataset on first use (`units` is only used then), appends `values`
  /// and flushes the file so a long run's series survive a crash in the
  /// .partial file. Each call flushes: append a batch of samples per call
  /// rather than one sample per time step. Throws if `dataset` exists and is
  /// not an appendable 1-D float64 series.
  void append(const std::string& dataset,
              const std::vector<double>& values,
              const std::string& units = "");
  /// Flushes all buffered data and metadata to the .partial file.
  void flush();

  /// Closes the file, syncs it to disk and renames .partial -> path (atomic
  /// rename, replacing an older file at `path`); returns path. A second call
  /// only returns path. Any write after finalize() throws.
  std::string finalize();
  /// The final path (without ".partial").
  const std::string& path() const;
  /// The name the file has until finalize(): path() + ".partial".
  const std::string& partial_path() const;
  /// True once finalize() has succeeded.
  bool finalized() const;

 private:
  void require_open(const std::string& what) const;
  [[noreturn]] void fail(const std::string& what,
                         const std::string& object,
                         const std::string& detail) const;
  bool exists(const std::string& object) const;
  void write_array(const std::string& dataset,
                   int rank,
                   const unsigned long long* dims,
                   std::int64_t file_type,
                   std::int64_t mem_type,
                   const void* data,
                   const std::string& units);
  /// Creates or replaces a scalar attribute of `object` (a group made if missing).
  void write_scalar_attribute(const std::string& object,
                              const std::string& name,
                              std::int64_t file_type,
                              std::int64_t memory_type,
                              const void* value);
  void write_units(std::int64_t object_id, const std::string& dataset, const std::string& units);

  std::string path_;
  std::string partial_;
  std::int64_t file_ = -1;  // hid_t of the open file, -1 once closed
  bool finalized_ = false;
};

}  // namespace tumbler::coupling::io
