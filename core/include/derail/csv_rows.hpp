// Rows of numbers for CSV streams (timeseries.csv, instruments.csv),
// formatted and written by a thread (CsvWriter) that a run's streams
// share, so that formatting the shortest round-trip text of every number
// (and finding the angles of an orientation) stays off the stepping loop.
// The bytes are those of formatting the rows in order on the caller's
// thread: each stream's rows leave in the order they were given.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <ostream>
#include <thread>
#include <vector>

#include <Eigen/Geometry>

namespace derail {

class CsvRows;

// The thread that formats and writes the rows of one or more CsvRows,
// block by block in the order they were given. One thread for a run's
// streams: a second one was a second thread to start, and to share the
// machine's cores with the stepping (docs/performance.md "Session 21").
class CsvWriter {
 public:
  CsvWriter();
  ~CsvWriter();  // writes every block given, then stops the thread
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

 private:
  friend class CsvRows;
  struct Block {
    CsvRows* rows = nullptr;              // whose rows: their stream and orientations
    std::vector<double> values;
    std::vector<std::uint32_t> row_ends;  // end of each row in values
  };
  // Queues a full block for its stream.
  void give(Block&& full);
  // An empty block: a spare if there is one (a fresh 256 kB block would be
  // new pages to fault in, each time).
  Block take_spare();
  // Until every block `rows` has given is written.
  void wait_written(const CsvRows& rows);
  void run();

  std::mutex mutex_;
  std::condition_variable wake_, written_;
  std::deque<Block> queue_;
  std::vector<Block> spare_;
  bool done_ = false;
  std::thread worker_;
};

class CsvRows {
 public:
  // `out` receives the rows, formatted by `writer`'s thread (null: by a
  // thread of the rows' own). A null `out` drops them, and no thread runs.
  explicit CsvRows(std::ostream* out, CsvWriter* writer = nullptr);
  ~CsvRows();  // finish()
  CsvRows(const CsvRows&) = delete;
  CsvRows& operator=(const CsvRows&) = delete;

  void put(double v) {
    if (out_ != nullptr) current_.values.push_back(v);
  }
  // A unit quaternion (w, x, y, z) given as four values and written as
  // three, its roll, pitch and yaw (roll_pitch_yaw in record.hpp): the
  // writer's thread finds the angles. Where the rows have one is set by
  // orientations_at() before the first row.
  void put_orientation(const Eigen::Quaterniond& q) {
    if (out_ == nullptr) return;
    for (const double v : {q.w(), q.x(), q.y(), q.z()}) current_.values.push_back(v);
  }
  // The place in a row (counted in values given) of each orientation, in order.
  void orientations_at(std::vector<std::uint32_t> starts) { orientations_ = std::move(starts); }
  void end_row();
  // Writes every row given so far; later rows are dropped. The stream is
  // not flushed.
  void finish();

 private:
  friend class CsvWriter;
  std::ostream* out_;
  std::unique_ptr<CsvWriter> own_writer_;
  CsvWriter* writer_;
  std::vector<std::uint32_t> orientations_;  // read by the writer once it has a block
  CsvWriter::Block current_;
  long given_ = 0, written_ = 0;  // blocks; under the writer's mutex
};

}  // namespace derail
