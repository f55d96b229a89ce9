// Signals sampled together over a whole run, one row a sample: the
// instruments' channels, the stability recorder's signals. They are kept
// row-major in chunks of kChunkValues, taken from the run's output thread
// with their pages faulted in already (csv_rows.hpp): a sample is one
// stream of stores into memory ready for it. A vector per signal was a
// stream each, and a page fault every 512 samples of each
// (docs/performance.md "Session 21").
#pragma once

#include <cstddef>
#include <vector>

#include "derail/csv_rows.hpp"

namespace derail {

class SignalTable {
 public:
  SignalTable() = default;
  // `width` signals; memory from `thread` (null: faulted in here).
  explicit SignalTable(std::size_t width, OutputThread* thread = nullptr) : width_(width), thread_(thread) {}
  SignalTable(SignalTable&&) = default;
  SignalTable& operator=(SignalTable&&) = default;
  SignalTable(const SignalTable&) = delete;
  SignalTable& operator=(const SignalTable&) = delete;

  // The next value of the sample being written: width() of them a sample.
  void put(double v) {
    if (next_ == chunk_end_) add_chunk();
    *next_++ = v;
    ++count_;
  }

  std::size_t width() const { return width_; }
  std::size_t rows() const { return width_ == 0 ? 0 : count_ / width_; }
  double at(std::size_t row, std::size_t column) const { return value(row * width_ + column); }
  // One signal's samples (a copy).
  std::vector<double> column(std::size_t c) const;

 private:
  double value(std::size_t i) const { return chunks_[i / kChunkValues][i % kChunkValues]; }
  void add_chunk();

  std::size_t width_ = 0;
  OutputThread* thread_ = nullptr;
  std::vector<std::vector<double>> chunks_;  // each kBlockValues long, the first kChunkValues used
  double* next_ = nullptr;
  double* chunk_end_ = nullptr;
  std::size_t count_ = 0;
};

}  // namespace derail
