#include "derail/signal_table.hpp"

#include "populated.hpp"

namespace derail {

void SignalTable::add_chunk() {
  chunks_.push_back(thread_ != nullptr ? thread_->take_memory() : populated_zeros(kBlockValues));
  next_ = chunks_.back().data();
  chunk_end_ = next_ + kChunkValues;
}

std::vector<double> SignalTable::column(std::size_t c) const {
  std::vector<double> out;
  out.reserve(rows());
  for (std::size_t i = c; i < count_; i += width_) out.push_back(value(i));
  return out;
}

}  // namespace derail
