#include "tumbler/coupling/io/series_stream.h"

#include <algorithm>
#include <stdexcept>

#include "tumbler/coupling/io/result_file.h"

namespace tumbler::coupling::io {

void SeriesStream::put(const std::string& dataset,
                       const std::vector<double>& series,
                       const std::string& units,
                       std::size_t complete) {
  std::size_t& done = written_[dataset];
  const std::size_t end = std::min(complete, series.size());
  if (end < done)
    throw std::logic_error("series '" + dataset + "' shrank below the " + std::to_string(done) +
                           " samples already written");
  if (end == done && done > 0)
    return;
  file_.append(dataset,
               std::vector<double>(series.begin() + long(done), series.begin() + long(end)), units);
  done = end;
}

}  // namespace tumbler::coupling::io
