#include "derail/signal_table.hpp"

#include "populated.hpp"

namespace derail {

void SignalTable::add_chunk() {
  if (thread_ != nullptr) {
    chunks_.push_back(thread_->take_memory());
  } else {
    chunks_.emplace_back();
    reserve_populated(chunks_.back(), kBlockValues);
    chunks_.back().resize(kBlockValues);
  }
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
