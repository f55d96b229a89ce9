// SignalTable (core/include/derail/signal_table.hpp): rows of signals kept
// in chunks, with memory from an output thread or its own, give back each
// signal's samples in order across the chunks' ends.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "derail/signal_table.hpp"

namespace derail {
namespace {

TEST(SignalTable, ColumnsComeBackAcrossChunks) {
  OutputThread thread;
  // Width 7 does not divide a chunk: rows straddle the chunks' ends.
  constexpr std::size_t kWidth = 7, kRows = 3 * kChunkValues / kWidth + 5;
  for (OutputThread* source : {&thread, static_cast<OutputThread*>(nullptr)}) {
    SignalTable table(kWidth, source);
    for (std::size_t r = 0; r < kRows; ++r)
      for (std::size_t c = 0; c < kWidth; ++c) table.put(std::sin(double(r)) * double(c + 1));
    ASSERT_EQ(table.rows(), kRows);
    for (std::size_t c = 0; c < kWidth; ++c) {
      const std::vector<double> column = table.column(c);
      ASSERT_EQ(column.size(), kRows);
      for (std::size_t r = 0; r < kRows; ++r) {
        ASSERT_EQ(column[r], std::sin(double(r)) * double(c + 1)) << r << " " << c;
        ASSERT_EQ(table.at(r, c), column[r]);
      }
    }
  }
}

}  // namespace
}  // namespace derail
