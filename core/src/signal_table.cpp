#include "derail/signal_table.hpp"

#include "populated.hpp"

namespace derail {

SignalTable::SignalTable(std::size_t width, std::size_t rows) : width_(width) {
  reserve_populated(values_, width * rows);
}

std::vector<double> SignalTable::column(std::size_t c) const {
  std::vector<double> out;
  out.reserve(rows());
  for (std::size_t i = c; i < values_.size(); i += width_) out.push_back(values_[i]);
  return out;
}

}  // namespace derail
