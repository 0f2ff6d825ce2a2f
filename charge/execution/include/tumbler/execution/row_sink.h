#pragma once
/// @file row_sink.h
/// Where a row function of Exec::build_rows puts its items: it counts every item pushed and
/// stores those that fit the space it was given. A backend that knows each row's length only
/// after finding its items (a neighbour list) finds them once on the CPU, into a per-thread
/// buffer that grows when a row did not fit, and twice on the GPU (count, then write at the row's
/// offset).

#include "tumbler/execution/host_device.h"

namespace tumbler::execution {

template <class Item>
struct RowSink {
  Item* out;     ///< space for the row's items (null: only count)
  int count;     ///< items pushed so far
  int capacity;  ///< items `out` holds

  TUMBLER_HD_INLINE void push(const Item& item) {
    if (count < capacity)
      out[count] = item;
    ++count;
  }
  TUMBLER_HD_INLINE bool fitted() const { return count <= capacity; }
};

}  // namespace tumbler::execution
