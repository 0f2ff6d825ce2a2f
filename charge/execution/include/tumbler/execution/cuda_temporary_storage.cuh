#pragma once
/// @file cuda_temporary_storage.cuh
/// The scratch memory of thrust's and CUB's algorithms (reductions, scans, sorts), kept between
/// calls. thrust's default takes it with cudaMalloc and gives it back with cudaFree on every call,
/// and both wait for the whole device: a reduction then costs two device-wide waits besides its
/// kernels, which in the liner's step cost more than its force (validation/perf/RESULTS.md). A
/// block given back here is kept and handed out again; all the policy's work is on the default
/// stream, which orders a block's next use after its last.
///
/// One instance per process (temporary_storage()), used from the host thread that drives the
/// solvers.

#include <cuda_runtime.h>

#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>

namespace tumbler::execution {

/// The allocator thrust::cuda::par(allocator) takes: blocks of at least the bytes asked for.
class CudaTemporaryStorage {
 public:
  using value_type = char;

  CudaTemporaryStorage() = default;
  CudaTemporaryStorage(const CudaTemporaryStorage&) = delete;
  CudaTemporaryStorage& operator=(const CudaTemporaryStorage&) = delete;
  ~CudaTemporaryStorage() {
    // At exit the runtime may be gone already; its error is of no use then.
    for (auto& [bytes, p] : free_)
      cudaFree(p);
    for (auto& [p, bytes] : lent_)
      cudaFree(p);
  }

  char* allocate(std::ptrdiff_t bytes) {
    const std::size_t want = bytes > 0 ? std::size_t(bytes) : 1;
    // The smallest kept block that is large enough, unless it is over twice the size asked for
    // (a sort's large block would otherwise serve every small reduction while the sort waits).
    auto it = free_.lower_bound(want);
    if (it != free_.end() && it->first <= 2 * want + 4096) {
      char* p = it->second;
      lent_.emplace(p, it->first);
      free_.erase(it);
      return p;
    }
    void* p = nullptr;
    const cudaError_t e = cudaMalloc(&p, want);
    if (e != cudaSuccess)
      throw std::runtime_error("CUDA temporary storage: cudaMalloc of " + std::to_string(want) +
                               " bytes: " + cudaGetErrorString(e));
    lent_.emplace(static_cast<char*>(p), want);
    return static_cast<char*>(p);
  }

  void deallocate(char* p, std::size_t) {
    const auto it = lent_.find(p);
    if (it == lent_.end())
      throw std::logic_error("CUDA temporary storage: a block it did not lend was given back");
    free_.emplace(it->second, p);
    lent_.erase(it);
  }

 private:
  std::multimap<std::size_t, char*> free_;  ///< by size
  std::map<char*, std::size_t> lent_;       ///< its size
};

/// The process's temporary storage (one for every translation unit: an inline function's static).
inline CudaTemporaryStorage& temporary_storage() {
  static CudaTemporaryStorage storage;
  return storage;
}

}  // namespace tumbler::execution
