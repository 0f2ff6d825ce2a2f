#pragma once
/// @file cuda_execution.cuh
/// Execution policy of the CUDA backend: plain device allocations (never managed
/// memory), one thread per item, thrust and CUB for scans, sorts and reductions, their scratch
/// memory kept between calls (cuda_temporary_storage.cuh).

#include <cuda_runtime.h>
#include <thrust/execution_policy.h>
#include <thrust/iterator/counting_iterator.h>
#include <thrust/iterator/transform_iterator.h>
#include <thrust/scan.h>
#include <thrust/sort.h>
#include <thrust/transform_reduce.h>

#include <cub/device/device_reduce.cuh>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "tumbler/execution/cuda_temporary_storage.cuh"
#include "tumbler/execution/host_device.h"
#include "tumbler/execution/row_sink.h"
#include "tumbler/execution/sums.h"

/// Throws on a CUDA error, naming the call and where it was made.
#define TUMBLER_CUDA_CHECK(call)                                                                 \
  do {                                                                                           \
    const cudaError_t tumbler_error = (call);                                                    \
    if (tumbler_error != cudaSuccess)                                                            \
      throw std::runtime_error(std::string("CUDA error in ") + #call + " at " + __FILE__ + ":" + \
                               std::to_string(__LINE__) + ": " +                                 \
                               cudaGetErrorString(tumbler_error));                               \
  } while (0)

namespace tumbler::execution {

/// True when a CUDA device is present; on a machine without a driver it clears the sticky error.
inline bool cuda_device_present() {
  int count = 0;
  if (cudaGetDeviceCount(&count) != cudaSuccess) {
    cudaGetLastError();
    return false;
  }
  return count > 0;
}

template <class T>
class DeviceBuffer {
 public:
  DeviceBuffer() = default;
  DeviceBuffer(const DeviceBuffer&) = delete;
  DeviceBuffer& operator=(const DeviceBuffer&) = delete;
  DeviceBuffer(DeviceBuffer&& o) noexcept { swap(o); }
  DeviceBuffer& operator=(DeviceBuffer&& o) noexcept {
    swap(o);
    return *this;
  }
  ~DeviceBuffer() {
    if (ptr_)
      cudaFree(ptr_);
  }

  /// Sets the size; contents are not preserved when the capacity grows.
  void resize(std::size_t n) {
    if (n > capacity_) {
      if (ptr_)
        TUMBLER_CUDA_CHECK(cudaFree(ptr_));
      ptr_ = nullptr;
      const std::size_t grown = n + n / 4;  // room for lists that grow a little between builds
      TUMBLER_CUDA_CHECK(cudaMalloc(&ptr_, grown * sizeof(T)));
      capacity_ = grown;
    }
    size_ = n;
  }
  void upload(const std::vector<T>& v) {
    resize(v.size());
    if (!v.empty())
      TUMBLER_CUDA_CHECK(cudaMemcpy(ptr_, v.data(), v.size() * sizeof(T), cudaMemcpyHostToDevice));
  }
  void download(std::vector<T>& v) const {
    v.resize(size_);
    if (size_)
      TUMBLER_CUDA_CHECK(cudaMemcpy(v.data(), ptr_, size_ * sizeof(T), cudaMemcpyDeviceToHost));
  }
  T* data() { return ptr_; }
  const T* data() const { return ptr_; }
  std::size_t size() const { return size_; }
  void swap(DeviceBuffer& o) {
    std::swap(ptr_, o.ptr_);
    std::swap(size_, o.size_);
    std::swap(capacity_, o.capacity_);
  }

 private:
  T* ptr_ = nullptr;
  std::size_t size_ = 0, capacity_ = 0;
};

/// thrust's algorithms on the default stream, their scratch from temporary_storage().
inline auto thrust_policy() {
  return thrust::cuda::par(temporary_storage());
}

template <class F>
__global__ void for_each_kernel(int n, F f) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n)
    f(i);
}

struct CudaExecution {
  static constexpr bool on_device = true;  ///< whether buffers live in GPU memory
  template <class T>
  using Buffer = DeviceBuffer<T>;
  static constexpr int block = 128;

  template <class F>
  static void for_each(int n, F f) {
    if (n <= 0)
      return;
    for_each_kernel<<<(n + block - 1) / block, block>>>(n, f);
    TUMBLER_CUDA_CHECK(cudaGetLastError());
  }

  /// f(0) in a one-thread kernel, queued after the work before it (see CpuExecution::run_once).
  template <class F>
  static void run_once(F f) {
    for_each(1, f);
  }

  template <class F>
  static double sum_of(int n, F f) {
    if (n <= 0)
      return 0.0;
    return thrust::transform_reduce(thrust_policy(), thrust::counting_iterator<int>(0),
                                    thrust::counting_iterator<int>(n), f, 0.0,
                                    thrust::plus<double>());
  }

  /// The sums of f(0) .. f(n-1) (f returns Sums<K>). CUB's reduction loads each item once, so f
  /// is called once for each i, and it may update item i and return its share, as on the CPU.
  template <int K, class F>
  static Sums<K> sums_of(int n, F f) {
    if (n <= 0)
      return Sums<K>::zero();
    return thrust::transform_reduce(thrust_policy(), thrust::counting_iterator<int>(0),
                                    thrust::counting_iterator<int>(n), f, Sums<K>::zero(),
                                    thrust::plus<Sums<K>>());
  }

  /// sums_of's sums written to *out in device memory (an element of a Buffer), without waiting
  /// for them: the host goes on queueing work, and whatever reads *out later on the device sees
  /// them.
  template <int K, class F>
  static void sums_into(int n, F f, Sums<K>* out) {
    if (n <= 0) {
      run_once([=] __device__(int) { *out = Sums<K>::zero(); });
      return;
    }
    const thrust::transform_iterator<F, thrust::counting_iterator<int>, Sums<K>> items(
        thrust::counting_iterator<int>(0), f);
    std::size_t bytes = 0;
    TUMBLER_CUDA_CHECK(cub::DeviceReduce::Reduce(nullptr, bytes, items, out, n,
                                                 thrust::plus<Sums<K>>(), Sums<K>::zero()));
    CudaTemporaryStorage& storage = temporary_storage();
    char* scratch = storage.allocate(std::ptrdiff_t(bytes));
    const cudaError_t launched = cub::DeviceReduce::Reduce(
        scratch, bytes, items, out, n, thrust::plus<Sums<K>>(), Sums<K>::zero());
    storage.deallocate(scratch, bytes);  // the stream orders its next use after this reduction
    TUMBLER_CUDA_CHECK(launched);
  }

  /// The largest of f(0) .. f(n-1) (-inf for none).
  template <class F>
  static double max_of(int n, F f) {
    return thrust::transform_reduce(thrust_policy(), thrust::counting_iterator<int>(0),
                                    thrust::counting_iterator<int>(n < 0 ? 0 : n), f,
                                    -std::numeric_limits<double>::infinity(),
                                    thrust::maximum<double>());
  }
  static int exclusive_scan(const int* counts, int* offsets, int n) {
    thrust::exclusive_scan(thrust_policy(), counts, counts + n, offsets);
    int last_offset = 0, last_count = 0;
    if (n > 0) {
      TUMBLER_CUDA_CHECK(
          cudaMemcpy(&last_offset, offsets + n - 1, sizeof(int), cudaMemcpyDeviceToHost));
      TUMBLER_CUDA_CHECK(
          cudaMemcpy(&last_count, counts + n - 1, sizeof(int), cudaMemcpyDeviceToHost));
    }
    const int total = last_offset + last_count;
    TUMBLER_CUDA_CHECK(cudaMemcpy(offsets + n, &total, sizeof(int), cudaMemcpyHostToDevice));
    return total;
  }

  /// Rows of items found by row(i, sink) (see CpuExecution::build_rows): counted into `counts`,
  /// scanned into `offsets`, then found again and written at each row's offset.
  template <class Item, class F>
  static int build_rows(int n, F row, int* counts, int* offsets, DeviceBuffer<Item>& items) {
    for_each(n, [=] __device__(int i) {
      RowSink<Item> sink{nullptr, 0, 0};
      row(i, sink);
      counts[i] = sink.count;
    });
    const int total = exclusive_scan(counts, offsets, n);
    items.resize(std::size_t(total > 1 ? total : 1));
    Item* out = items.data();
    for_each(n, [=] __device__(int i) {
      RowSink<Item> sink{out + offsets[i], 0, offsets[i + 1] - offsets[i]};
      row(i, sink);
    });
    return total;
  }

  static void sort_by_key(int* keys, int* values, int n, int /*key_range*/) {
    thrust::stable_sort_by_key(thrust_policy(), keys, keys + n, values);
  }

  template <class T>
  static T read(const T* p) {
    T v;
    TUMBLER_CUDA_CHECK(cudaMemcpy(&v, p, sizeof(T), cudaMemcpyDeviceToHost));
    return v;
  }
  template <class T>
  static void write(T* p, T v) {
    TUMBLER_CUDA_CHECK(cudaMemcpy(p, &v, sizeof(T), cudaMemcpyHostToDevice));
  }
};

}  // namespace tumbler::execution
