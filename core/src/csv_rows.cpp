#include "derail/csv_rows.hpp"

#include <string>
#include <utility>

#include "derail/record.hpp"
#include "populated.hpp"

namespace derail {
namespace {

// Rows go to the thread in blocks of about this many values (256 kB).
constexpr std::size_t kBlockValues = std::size_t(1) << 15;

}  // namespace

CsvRows::CsvRows(std::ostream* out) : out_(out) {
  if (out_ == nullptr) return;
  reserve_populated(current_.values, kBlockValues + 1024);
  worker_ = std::thread(&CsvRows::run, this);
}

CsvRows::~CsvRows() { finish(); }

void CsvRows::end_row() {
  if (out_ == nullptr) return;
  current_.row_ends.push_back(std::uint32_t(current_.values.size()));
  if (current_.values.size() < kBlockValues) return;
  Block next;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(std::move(current_));
    if (!spare_.empty()) {
      next = std::move(spare_.back());
      spare_.pop_back();
    }
  }
  wake_.notify_one();
  next.values.clear();
  next.row_ends.clear();
  if (next.values.capacity() < kBlockValues + 1024) reserve_populated(next.values, kBlockValues + 1024);
  current_ = std::move(next);
}

void CsvRows::finish() {
  if (!worker_.joinable()) return;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!current_.row_ends.empty()) queue_.push_back(std::move(current_));
    done_ = true;
  }
  wake_.notify_one();
  worker_.join();
  current_ = Block{};
  out_ = nullptr;
}

void CsvRows::run() {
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
    text.clear();
    std::size_t first = 0;
    for (const std::uint32_t end : block.row_ends) {
      for (std::size_t i = first; i < end; ++i) {
        if (i > first) text += ',';
        append_number(text, block.values[i]);
      }
      text += '\n';
      first = end;
    }
    out_->write(text.data(), std::streamsize(text.size()));
    const std::lock_guard<std::mutex> lock(mutex_);
    if (spare_.size() < 2) spare_.push_back(std::move(block));
  }
}

}  // namespace derail
