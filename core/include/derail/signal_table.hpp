// Signals sampled together over a whole run, one row a sample: the
// instruments' channels, the stability recorder's signals. They are kept
// row-major in one block reserved for the whole run and populated at once,
// so that a sample is one stream of stores into memory already mapped; a
// vector per signal was a stream each, and a page fault every 512 samples
// of each (docs/performance.md "Session 21").
#pragma once

#include <cstddef>
#include <vector>

namespace derail {

class SignalTable {
 public:
  SignalTable() = default;
  // `width` signals, with room for `rows` samples (more regrow the block).
  SignalTable(std::size_t width, std::size_t rows);

  // The next value of the sample being written: width() of them a sample.
  void put(double v) { values_.push_back(v); }

  std::size_t width() const { return width_; }
  std::size_t rows() const { return width_ == 0 ? 0 : values_.size() / width_; }
  double at(std::size_t row, std::size_t column) const { return values_[row * width_ + column]; }
  // One signal's samples (a copy).
  std::vector<double> column(std::size_t c) const;

 private:
  std::size_t width_ = 0;
  std::vector<double> values_;
};

}  // namespace derail
