// The process's memory budget (memory.h): the limit, the resident set read from /proc, and the
// check before each large allocation. The design (resident set plus the request, rather than a
// ledger of registered buffers) is explained in the header.

#include <voxnav/core/memory.h>

#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <voxnav/core/errors.h>

namespace voxnav {
namespace {
std::atomic<std::size_t> g_limit{0};  // 0 = default

std::size_t defaultLimit() {
  const std::size_t phys = physicalMemoryBytes();
  return phys == 0 ? std::numeric_limits<std::size_t>::max() : phys / 4 * 3;
}
}  // namespace

std::size_t physicalMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long pageSize = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || pageSize <= 0) return 0;
  return static_cast<std::size_t>(pages) * static_cast<std::size_t>(pageSize);
}

std::size_t memoryLimit() {
  const std::size_t l = g_limit.load(std::memory_order_relaxed);
  return l == 0 ? defaultLimit() : l;
}

void setMemoryLimit(std::size_t bytes) { g_limit.store(bytes, std::memory_order_relaxed); }

void requireMemory(std::size_t bytes, const std::string& what) {
  const std::size_t limit = memoryLimit();
  if (bytes > limit) throw MemoryLimitError(what, bytes, limit);
  if (bytes < kSmallRequestBytes) return;
  std::size_t used = residentBytes();
  if (used <= limit - bytes) return;
#if defined(__GLIBC__)
  // Freed memory that glibc still holds counts as resident; give it back before judging.
  ::malloc_trim(0);
  used = residentBytes();
  if (used <= limit - bytes) return;
#endif
  throw MemoryLimitError(what, bytes, limit, used);
}

std::size_t checkedBytes(std::size_t elementCount, std::size_t elementSize, const std::string& what) {
  if (elementSize != 0 && elementCount > std::numeric_limits<std::size_t>::max() / elementSize) {
    throw MemoryLimitError(what, std::numeric_limits<std::size_t>::max(), memoryLimit());
  }
  return elementCount * elementSize;
}

std::size_t parseByteSize(const std::string& text) {
  std::size_t pos = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &pos);
  } catch (const std::exception&) {
    throw std::invalid_argument("not a memory size: '" + text + "' (expected e.g. 512M, 2G, 1.5GiB)");
  }
  std::string unit;
  for (std::size_t i = pos; i < text.size(); ++i) {
    if (!std::isspace(static_cast<unsigned char>(text[i]))) unit += static_cast<char>(std::toupper(text[i]));
  }
  double scale = 1.0;
  if (unit.empty() || unit == "B") scale = 1.0;
  else if (unit == "K" || unit == "KB" || unit == "KIB") scale = 1024.0;
  else if (unit == "M" || unit == "MB" || unit == "MIB") scale = 1024.0 * 1024.0;
  else if (unit == "G" || unit == "GB" || unit == "GIB") scale = 1024.0 * 1024.0 * 1024.0;
  else if (unit == "T" || unit == "TB" || unit == "TIB") scale = 1024.0 * 1024.0 * 1024.0 * 1024.0;
  else throw std::invalid_argument("unknown memory unit '" + unit + "' in '" + text + "' (use K, M, G or T)");
  const double bytes = value * scale;
  if (!(bytes >= 0.0) || !std::isfinite(bytes) || bytes > 1.8e19) {
    throw std::invalid_argument("memory size out of range: '" + text + "'");
  }
  return static_cast<std::size_t>(bytes);
}

std::string formatBytes(std::size_t bytes) {
  const char* units[] = {"B", "KB", "MB", "GB", "TB", "PB", "EB"};
  double v = static_cast<double>(bytes);
  int u = 0;
  while (v >= 1024.0 && u < 6) {
    v /= 1024.0;
    ++u;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.2f %s", v, units[u]);
  return buf;
}

std::size_t peakResidentBytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) {
      return static_cast<std::size_t>(std::stoull(line.substr(6))) * 1024;  // value is in kB
    }
  }
  return 0;
}

std::size_t residentBytes() {
  // statm: "size resident shared text lib data dt" in pages. A raw read: this runs before every
  // large allocation, so no stream and no allocation.
  const int fd = ::open("/proc/self/statm", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  char buf[128];
  const ssize_t n = ::read(fd, buf, sizeof buf - 1);
  ::close(fd);
  if (n <= 0) return 0;
  buf[n] = '\0';
  unsigned long long size = 0, resident = 0;
  if (std::sscanf(buf, "%llu %llu", &size, &resident) != 2) return 0;
  const long page = sysconf(_SC_PAGESIZE);
  return page > 0 ? static_cast<std::size_t>(resident) * static_cast<std::size_t>(page) : 0;
}

AddressSpan hugePageSpan(std::uintptr_t begin, std::size_t bytes) {
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  if (bytes > std::numeric_limits<std::uintptr_t>::max() - begin - kHuge) return {};  // no wrap-around
  const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1), last = (begin + bytes) & ~(kHuge - 1);
  return last > first ? AddressSpan{first, last} : AddressSpan{};
}

void adviseHugePages(void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (data == nullptr) return;
  const AddressSpan span = hugePageSpan(reinterpret_cast<std::uintptr_t>(data), bytes);
  if (span.last > span.first) ::madvise(reinterpret_cast<void*>(span.first), span.last - span.first, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

void retainFreedMemory() {
#if defined(__GLIBC__)
  // No block gets a mapping of its own (1 GiB is more than any one allocation of a scan's), and
  // the heap is not trimmed below its peak.
  ::mallopt(M_MMAP_THRESHOLD, 1 << 30);
  ::mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
#endif
}

}  // namespace voxnav
