#pragma once
/// @file cpu_execution.h
/// Execution policy of the CPU backend: host buffers and OpenMP loops.

#include <omp.h>

#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

#include "tumbler/execution/host_device.h"
#include "tumbler/execution/row_sink.h"
#include "tumbler/execution/sums.h"

namespace tumbler::execution {

/// A host array with the interface the solver core expects of any backend's buffer.
template <class T>
class HostBuffer {
 public:
  HostBuffer() = default;
  HostBuffer(const HostBuffer&) = delete;
  HostBuffer& operator=(const HostBuffer&) = delete;
  HostBuffer(HostBuffer&&) noexcept = default;
  HostBuffer& operator=(HostBuffer&&) noexcept = default;

  void resize(std::size_t n) { data_.resize(n); }
  void upload(const std::vector<T>& v) { data_ = v; }
  void download(std::vector<T>& v) const { v = data_; }
  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  std::size_t size() const { return data_.size(); }
  void swap(HostBuffer& o) { data_.swap(o.data_); }

 private:
  std::vector<T> data_;
};

struct CpuExecution {
  static constexpr bool on_device = false;  ///< whether buffers live in GPU memory
  template <class T>
  using Buffer = HostBuffer<T>;

  template <class F>
  static void for_each(int n, F f) {
    // Static schedule: particles are sorted by cell, so neighbouring slots cost about the same.
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i)
      f(i);
  }

  /// The sums of f(0) .. f(n-1) (f returns Sums<K>) in fixed blocks, each summed in order in
  /// parallel, then the block sums in block order: the same additions whatever the thread count.
  /// f is called once for each i, so it may update item i and return its share.
  /// (An OpenMP reduction combines per-thread partial sums, so its round-off, and with it the wall
  /// torque, changed with the thread count although the particles' motion does not.)
  template <int K, class F>
  static Sums<K> sums_of(int n, F f) {
    constexpr int kBlock = 1024;
    const int blocks = (n + kBlock - 1) / kBlock;
    std::vector<Sums<K>> partial(std::size_t(std::max(blocks, 0)), Sums<K>::zero());
#pragma omp parallel for schedule(static)
    for (int b = 0; b < blocks; ++b) {
      Sums<K> s = Sums<K>::zero();
      const int end = std::min(n, (b + 1) * kBlock);
      for (int i = b * kBlock; i < end; ++i)
        s = s + f(i);
      partial[std::size_t(b)] = s;
    }
    Sums<K> s = Sums<K>::zero();
    for (const Sums<K>& p : partial)
      s = s + p;
    return s;
  }

  /// f(0) once where the buffers are (here on the host; on the GPU a one-thread kernel, queued
  /// after the work before it): an update of a few values in a Buffer without a copy.
  template <class F>
  static void run_once(F f) {
    f(0);
  }

  /// sums_of's sums written to *out (an element of a Buffer: host memory here, device memory on
  /// the GPU, where the host does not wait for them).
  template <int K, class F>
  static void sums_into(int n, F f, Sums<K>* out) {
    *out = sums_of<K>(n, f);
  }

  /// The sum of f(0) .. f(n-1), in sums_of's order.
  template <class F>
  static double sum_of(int n, F f) {
    return sums_of<1>(n, [&](int i) { return Sums<1>{{f(i)}}; }).v[0];
  }

  /// The largest of f(0) .. f(n-1) (-inf for none).
  template <class F>
  static double max_of(int n, F f) {
    double m = -std::numeric_limits<double>::infinity();
#pragma omp parallel for reduction(max : m) schedule(static)
    for (int i = 0; i < n; ++i)
      m = std::max(m, double(f(i)));
    return m;
  }

  /// Rows of items whose lengths are known only once they are found (neighbour lists), in one
  /// pass: row(i, sink) pushes row i's items into a RowSink. Each thread finds its static share
  /// of the rows into its own buffer (a row that does not fit grows the buffer and is found
  /// again, so row must only read), then the rows are copied to `items` in row order:
  /// offsets[i] .. offsets[i + 1] are row i's, the same whatever the thread count. Returns the
  /// total. (`counts` is the GPU policy's; unused here.)
  template <class Item, class F>
  static int build_rows(int n, F row, int* /*counts*/, int* offsets, HostBuffer<Item>& items) {
    offsets[0] = 0;
#pragma omp parallel
    {
      const int t = omp_get_thread_num(), threads = omp_get_num_threads();
      const int first = int((long long)n * t / threads),
                last = int((long long)n * (t + 1) / threads);
      static thread_local std::vector<Item> found;
      if (found.empty())
        found.resize(1024);
      int used = 0;
      for (int i = first; i < last; ++i) {
        for (;;) {
          RowSink<Item> sink{found.data() + used, 0, int(found.size()) - used};
          row(i, sink);
          if (sink.fitted()) {
            offsets[i + 1] = sink.count;  // the row's length until the scan below
            used += sink.count;
            break;
          }
          found.resize(std::max(2 * found.size(), std::size_t(used + 2 * sink.count)));
        }
      }
#pragma omp barrier
#pragma omp single
      {
        for (int i = 0; i < n; ++i)
          offsets[i + 1] += offsets[i];
        items.resize(std::size_t(std::max(offsets[n], 1)));
      }  // (the single's barrier: every thread sees the offsets and the resized items)
      std::copy(found.begin(), found.begin() + used, items.data() + offsets[first]);
    }
    return offsets[n];
  }

  /// Stable counting sort of (key, value) pairs with keys in [0, key_range).
  static void sort_by_key(int* keys, int* values, int n, int key_range) {
    std::vector<int> start(std::size_t(key_range) + 1, 0);
    for (int i = 0; i < n; ++i)
      ++start[keys[i] + 1];
    for (int c = 0; c < key_range; ++c)
      start[c + 1] += start[c];
    std::vector<int> k(n), v(n);
    for (int i = 0; i < n; ++i) {
      const int at = start[keys[i]]++;
      k[at] = keys[i];
      v[at] = values[i];
    }
    std::copy(k.begin(), k.end(), keys);
    std::copy(v.begin(), v.end(), values);
  }

  template <class T>
  static T read(const T* p) {
    return *p;
  }
  template <class T>
  static void write(T* p, T v) {
    *p = v;
  }
};

}  // namespace tumbler::execution
