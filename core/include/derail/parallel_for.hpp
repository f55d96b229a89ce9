// Independent runs on a pool of threads (sweeps, the time-step check):
// each thread takes the next index until none is left or keep_going()
// turns false. Results must not depend on which thread ran what.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace derail {

// Runs work(i) for every i in [0, n) on `jobs` threads, each taking the
// next index, while keep_going() holds. `work` catches its own exceptions.
template <class Work, class Go>
void parallel_for(std::size_t n, int jobs, Work work, Go keep_going) {
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    while (keep_going()) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n) return;
      work(i);
    }
  };
  std::vector<std::thread> threads;
  const int count = std::max(1, std::min(jobs, int(std::min<std::size_t>(n, 1024))));
  for (int j = 0; j < count; ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
}

}  // namespace derail
