// Memory the run is about to write, faulted in before it is written.
// A page written for the first time costs a page fault; on the virtual
// machines derail is run and tested on one costs some 9 µs, and asking the
// kernel for a whole range at once (MADV_POPULATE_WRITE) some 0.7 µs a
// page (docs/performance.md "Session 21"): the blocks the output thread
// keeps ready for the recorders (csv_rows.hpp) are populated at once.
// Only page tables change: the contents and every output stay the same.
#pragma once

#include <cstddef>
#include <vector>

namespace derail {

// Faults in the pages under [data, data + bytes) for writing, where the
// kernel can (Linux 5.14 and later); elsewhere nothing happens, and the
// pages fault in when written, as before.
void populate_pages(const void* data, std::size_t bytes);

// n zeros, their pages populated before they are written.
inline std::vector<double> populated_zeros(std::size_t n) {
  std::vector<double> v;
  v.reserve(n);
  populate_pages(v.data(), v.capacity() * sizeof(double));
  v.resize(n);
  return v;
}

}  // namespace derail
