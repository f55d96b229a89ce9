#include "populated.hpp"

#include <cstdint>

#include <sys/mman.h>
#include <unistd.h>

namespace derail {

void populate_pages(const void* data, std::size_t bytes) {
#ifdef MADV_POPULATE_WRITE
  if (data == nullptr || bytes == 0) return;
  static const std::uintptr_t page = std::uintptr_t(sysconf(_SC_PAGESIZE));
  // Every page holding a byte of the range is mapped and writable (it holds
  // the caller's storage), so the range may be widened to whole pages.
  const std::uintptr_t begin = std::uintptr_t(data) & ~(page - 1);
  const std::uintptr_t end = (std::uintptr_t(data) + bytes + page - 1) & ~(page - 1);
  // A kernel without it answers EINVAL: the pages then fault in as written.
  (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE);
#else
  (void)data;
  (void)bytes;
#endif
}

}  // namespace derail
