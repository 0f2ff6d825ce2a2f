#pragma once
/// @file series_stream.h
/// A run's time series written as the run goes: each put() appends to the result file's
/// extendible dataset the samples added to the series since the previous put() of it
/// (ResultFile::append, which flushes), so a run that is killed leaves a readable .partial file
/// with everything up to its last put.

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace tumbler::coupling::io {

class ResultFile;

class SeriesStream {
 public:
  explicit SeriesStream(ResultFile& file) : file_(file) {}
  /// Appends series[written .. complete) to `dataset`, `complete` = the samples that are final
  /// (all of them by default; a per-revolution maximum still growing is not).
  void put(const std::string& dataset,
           const std::vector<double>& series,
           const std::string& units,
           std::size_t complete = static_cast<std::size_t>(-1));

 private:
  ResultFile& file_;
  std::map<std::string, std::size_t> written_;
};

}  // namespace tumbler::coupling::io
