#include "derail/csv_rows.hpp"

#include <string>
#include <utility>

#include "derail/record.hpp"
#include "populated.hpp"

namespace derail {
namespace {

// Rows go to the thread in blocks of about this many values (256 kB).
constexpr std::size_t kBlockValues = std::size_t(1) << 15;
constexpr std::size_t kSpareBlocks = 3;

void make_room(std::vector<double>& values) {
  if (values.capacity() < kBlockValues + 1024) reserve_populated(values, kBlockValues + 1024);
}

}  // namespace

CsvWriter::CsvWriter() : worker_(&CsvWriter::run, this) {}

CsvWriter::~CsvWriter() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  wake_.notify_one();
  worker_.join();
}

void CsvWriter::give(Block&& full) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++full.rows->given_;
    queue_.push_back(std::move(full));
  }
  wake_.notify_one();
}

CsvWriter::Block CsvWriter::take_spare() {
  Block next;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!spare_.empty()) {
      next = std::move(spare_.back());
      spare_.pop_back();
    }
  }
  next.values.clear();
  next.row_ends.clear();
  make_room(next.values);
  return next;
}

void CsvWriter::wait_written(const CsvRows& rows) {
  std::unique_lock<std::mutex> lock(mutex_);
  written_.wait(lock, [&rows] { return rows.written_ == rows.given_; });
}

void CsvWriter::run() {
  std::string text;
  text.reserve(std::size_t(1) << 20);  // a block's text, reused
  for (;;) {
    Block block;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return done_ || !queue_.empty(); });
      if (queue_.empty()) return;  // done, and nothing left
      block = std::move(queue_.front());
      queue_.pop_front();
    }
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
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      ++block.rows->written_;
      block.rows = nullptr;
      if (spare_.size() < kSpareBlocks) spare_.push_back(std::move(block));
    }
    written_.notify_all();
  }
}

CsvRows::CsvRows(std::ostream* out, CsvWriter* writer) : out_(out), writer_(writer) {
  if (out_ == nullptr) return;
  if (writer_ == nullptr) {
    own_writer_ = std::make_unique<CsvWriter>();
    writer_ = own_writer_.get();
  }
  current_.rows = this;
  make_room(current_.values);
}

CsvRows::~CsvRows() { finish(); }

void CsvRows::end_row() {
  if (out_ == nullptr) return;
  current_.row_ends.push_back(std::uint32_t(current_.values.size()));
  if (current_.values.size() < kBlockValues) return;
  writer_->give(std::move(current_));
  current_ = writer_->take_spare();
  current_.rows = this;
}

void CsvRows::finish() {
  if (out_ == nullptr) return;
  if (!current_.row_ends.empty()) writer_->give(std::move(current_));
  writer_->wait_written(*this);
  current_ = CsvWriter::Block{};
  out_ = nullptr;
  own_writer_.reset();
}

}  // namespace derail
