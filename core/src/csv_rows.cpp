#include "derail/csv_rows.hpp"

#include <string>
#include <utility>

#include "derail/record.hpp"
#include "populated.hpp"

namespace derail {
namespace {

// Blocks of memory kept ready, and written blocks kept for more rows.
constexpr std::size_t kReadyBlocks = 4;
constexpr std::size_t kSpareBlocks = 3;

// The streaming stores of a block reach memory before the block is handed
// on (the output thread reads them).
void fence_streaming_stores() {
#if defined(__SSE2__) && defined(__x86_64__)
  _mm_sfence();
#endif
}

}  // namespace

OutputThread::OutputThread() : worker_(&OutputThread::run, this) {}

OutputThread::~OutputThread() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  wake_.notify_one();
  worker_.join();
}

std::vector<double> OutputThread::take_memory() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!ready_.empty()) {
      std::vector<double> v = std::move(ready_.back());
      ready_.pop_back();
      wake_.notify_one();  // to make another ready
      return v;
    }
  }
  return populated_zeros(kBlockValues);
}

void OutputThread::give(Block&& full) {
  fence_streaming_stores();
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++full.rows->given_;
    queue_.push_back(std::move(full));
  }
  wake_.notify_one();
}

OutputThread::Block OutputThread::take_spare() {
  Block next;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!spare_.empty()) {
      next = std::move(spare_.back());
      spare_.pop_back();
    }
  }
  next.count = 0;
  next.row_ends.clear();
  if (next.values.size() < kBlockValues) next.values = take_memory();
  return next;
}

void OutputThread::wait_written(const CsvRows& rows) {
  std::unique_lock<std::mutex> lock(mutex_);
  written_.wait(lock, [&rows] { return rows.written_ == rows.given_; });
}

void OutputThread::run() {
  std::string text;
  text.reserve(std::size_t(1) << 20);  // a block's text, reused
  for (;;) {
    Block block;
    bool make_ready = false;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return done_ || !queue_.empty() || ready_.size() < kReadyBlocks; });
      if (!queue_.empty()) {
        block = std::move(queue_.front());
        queue_.pop_front();
      } else if (done_) {
        return;  // nothing left to write
      } else {
        make_ready = true;
      }
    }
    if (make_ready) {
      std::vector<double> memory = populated_zeros(kBlockValues);
      const std::lock_guard<std::mutex> lock(mutex_);
      ready_.push_back(std::move(memory));
      continue;
    }
    write(block, text);
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      ++block.rows->written_;
      block.rows = nullptr;
      if (spare_.size() < kSpareBlocks) spare_.push_back(std::move(block));
    }
    written_.notify_all();
  }
}

void OutputThread::write(Block& block, std::string& text) {
  const std::vector<std::uint32_t>& orientations = block.rows->orientations_;
  text.clear();
  std::size_t first = 0;
  for (const std::uint32_t end : block.row_ends) {
    auto orientation = orientations.begin();
    for (std::size_t i = first; i < end; ++i) {
      if (i > first) text += ',';
      if (orientation == orientations.end() || i - first != *orientation) {
        append_number(text, block.values[i]);
        continue;
      }
      const double* q = &block.values[i];
      const Vec3 angles = roll_pitch_yaw(Eigen::Quaterniond(q[0], q[1], q[2], q[3]));
      append_number(text, angles.x());
      for (int k = 1; k < 3; ++k) {
        text += ',';
        append_number(text, angles[k]);
      }
      i += 3;
      ++orientation;
    }
    text += '\n';
    first = end;
  }
  block.rows->out_->write(text.data(), std::streamsize(text.size()));
}

CsvRows::CsvRows(std::ostream* out, OutputThread* thread) : out_(out), thread_(thread) {
  if (out_ == nullptr) return;
  if (thread_ == nullptr) {
    own_thread_ = std::make_unique<OutputThread>();
    thread_ = own_thread_.get();
  }
  current_ = thread_->take_spare();
  current_.rows = this;
}

CsvRows::~CsvRows() { finish(); }

void CsvRows::grow() { current_.values.resize(2 * current_.values.size()); }

void CsvRows::end_row() {
  if (out_ == nullptr) return;
  current_.row_ends.push_back(std::uint32_t(current_.count));
  if (current_.count < kChunkValues) return;
  thread_->give(std::move(current_));
  current_ = thread_->take_spare();
  current_.rows = this;
}

void CsvRows::finish() {
  if (out_ == nullptr) return;
  if (!current_.row_ends.empty()) thread_->give(std::move(current_));
  thread_->wait_written(*this);
  current_ = OutputThread::Block{};
  out_ = nullptr;
  own_thread_.reset();
}

}  // namespace derail
