// The run's output thread, and rows of numbers for its CSV streams
// (timeseries.csv, instruments.csv). The thread formats and writes the
// rows, so that formatting the shortest round-trip text of every number
// (and finding the angles of an orientation) stays off the stepping loop;
// and it keeps blocks of memory ready for the rows and for the recorders'
// signals (SignalTable), so that the stepping thread does not fault their
// pages in (docs/performance.md "Session 21"). The bytes are those of
// formatting the rows in order on the caller's thread: each stream's rows
// leave in the order they were given.
#pragma once

#include <bit>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <ostream>
#include <thread>
#include <vector>

#include <Eigen/Geometry>
#if defined(__SSE2__) && defined(__x86_64__)
#include <immintrin.h>
#endif

namespace derail {

class CsvRows;

// Values a block of memory holds (264 kB): a CSV block's rows, or a chunk
// of a SignalTable (its first kChunkValues).
inline constexpr std::size_t kChunkValues = std::size_t(1) << 15;
inline constexpr std::size_t kBlockValues = kChunkValues + 1024;

// One thread for a run's output: it writes the CSV streams' rows block by
// block in the order they were given, and between blocks keeps a few
// blocks of memory ready. A page's first touch costs 4-9 µs on the
// virtual machines derail is run on, less than 0.1 µs once another
// thread has touched it.
class OutputThread {
 public:
  OutputThread();
  ~OutputThread();  // writes every block given, then stops the thread
  OutputThread(const OutputThread&) = delete;
  OutputThread& operator=(const OutputThread&) = delete;

  // kBlockValues zeros, their pages faulted in by this thread (or, when
  // none is ready, by the caller).
  std::vector<double> take_memory();

 private:
  friend class CsvRows;
  struct Block {
    CsvRows* rows = nullptr;              // whose rows: their stream and orientations
    std::vector<double> values;           // room; the first `count` are given
    std::size_t count = 0;
    std::vector<std::uint32_t> row_ends;  // end of each row in values
  };
  // Queues a full block for its stream.
  void give(Block&& full);
  // An empty block: one written (its memory in use already) if there is
  // one, else ready memory.
  Block take_spare();
  // Until every block `rows` has given is written.
  void wait_written(const CsvRows& rows);
  void run();
  void write(Block& block, std::string& text);

  std::mutex mutex_;
  std::condition_variable wake_, written_;
  std::deque<Block> queue_;
  std::vector<Block> spare_;
  std::vector<std::vector<double>> ready_;
  bool done_ = false;
  std::thread worker_;
};

class CsvRows {
 public:
  // `out` receives the rows, formatted by `thread` (null: by a thread of
  // the rows' own). A null `out` drops them, and no thread runs.
  explicit CsvRows(std::ostream* out, OutputThread* thread = nullptr);
  ~CsvRows();  // finish()
  CsvRows(const CsvRows&) = delete;
  CsvRows& operator=(const CsvRows&) = delete;

  void put(double v) {
    if (out_ == nullptr) return;
    if (current_.count == current_.values.size()) grow();
    store_streaming(&current_.values[current_.count++], v);
  }
  // A unit quaternion (w, x, y, z) given as four values and written as
  // three, its roll, pitch and yaw (roll_pitch_yaw in record.hpp): the
  // output thread finds the angles. Where the rows have one is set by
  // orientations_at() before the first row.
  void put_orientation(const Eigen::Quaterniond& q) {
    for (const double v : {q.w(), q.x(), q.y(), q.z()}) put(v);
  }
  // The place in a row (counted in values given) of each orientation, in order.
  void orientations_at(std::vector<std::uint32_t> starts) { orientations_ = std::move(starts); }
  void end_row();
  // Writes every row given so far; later rows are dropped. The stream is
  // not flushed.
  void finish();

 private:
  friend class OutputThread;
  // The values go round the cache: a block's lines were last read by the
  // output thread (on the other core), and a plain store to one waits for
  // that core to give it up.
  static void store_streaming(double* at, double v) {
#if defined(__SSE2__) && defined(__x86_64__)
    _mm_stream_si64(reinterpret_cast<long long*>(at), std::bit_cast<long long>(v));
#else
    *at = v;
#endif
  }
  void grow();  // a row longer than a block's room

  std::ostream* out_;
  std::unique_ptr<OutputThread> own_thread_;
  OutputThread* thread_;
  std::vector<std::uint32_t> orientations_;  // read by the thread once it has a block
  OutputThread::Block current_;
  long given_ = 0, written_ = 0;  // blocks; under the thread's mutex
};

}  // namespace derail
