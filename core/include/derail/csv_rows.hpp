// Rows of numbers for a CSV stream (timeseries.csv, instruments.csv),
// formatted and written by a thread of their own, so that formatting the
// shortest round-trip text of every number stays off the stepping loop.
// The bytes are those of formatting the rows in order on the caller's
// thread: the rows leave in the order they were given.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <ostream>
#include <thread>
#include <vector>

namespace derail {

class CsvRows {
 public:
  // `out` receives the rows; null: they are dropped (and no thread runs).
  explicit CsvRows(std::ostream* out);
  ~CsvRows();  // finish()
  CsvRows(const CsvRows&) = delete;
  CsvRows& operator=(const CsvRows&) = delete;

  void put(double v) {
    if (out_ != nullptr) current_.values.push_back(v);
  }
  void end_row();
  // Writes every row given so far and stops the thread; later rows are
  // dropped. The stream is not flushed.
  void finish();

 private:
  struct Block {
    std::vector<double> values;
    std::vector<std::uint32_t> row_ends;  // end of each row in values
  };
  void run();

  std::ostream* out_;
  Block current_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Block> queue_;
  // Blocks written, kept for the next rows: a fresh 256 kB block would be
  // new pages to fault in, each time.
  std::vector<Block> spare_;
  bool done_ = false;
  std::thread worker_;
};

}  // namespace derail
