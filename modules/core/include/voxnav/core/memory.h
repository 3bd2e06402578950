#pragma once
/// \file memory.h
/// \brief The memory budget of the whole process: every large allocation is checked against it
///        *before* it is made.
///
/// The budget is process-wide (like a ulimit): the command line sets it from `--max-memory`,
/// the default is 75% of physical memory. What it bounds is the process's resident set, the
/// number `/usr/bin/time` and the `--json` summary's `peak_memory_bytes` report: before each large
/// buffer (every DenseGrid, Image and GreyImage, a scan file's mapping and its decoded points, the
/// carving and rendering work buffers) the code calls requireMemory(bytes, what), which refuses
/// with MemoryLimitError when the resident set now plus the request would exceed the budget. So a
/// run either fits or stops early, at the first buffer that would not fit, with what needed how
/// much, instead of growing past the limit or being killed by the OOM killer half-way through.
///
/// Why the resident set and not a ledger of reserved bytes. A ledger (each big buffer registers its
/// size, RAII) counts only the buffers that register; the resident set counts everything the limit
/// is about: the program and its libraries (about 120 MB for voxnav, mostly the pages of PCL,
/// OpenCV and the other shared libraries), the libraries' internal buffers, a mapped scan file's
/// pages, the many small allocations no one would register, and memory still held after a buffer
/// was freed. It costs one read of `/proc/self/statm` (a few microseconds), so requests below
/// kSmallRequestBytes skip it: small buffers show up in the resident set at the next large check.
/// Its weaknesses, and how they are handled: (1) memory that was freed but that the allocator keeps
/// (glibc returns a freed heap top lazily) would count as used, so before refusing, requireMemory
/// returns the free heap to the system (malloc_trim) and reads the resident set again; (2) a buffer
/// reserved but not yet written is not resident yet, so each checked buffer is filled right after
/// it is allocated, before the next check; (3) two threads checking at once may both pass, so work
/// buffers are checked once for all threads before the threads start; (4) a step that allocates
/// without asking (a library's internals) is covered by one request for its measured need before
/// it starts (pipeline's evidence completion). tests/cli/test_cli_limits.cpp runs `voxnav
/// --max-memory N carve` under limits from below the first grid to above the peak and checks that
/// each run either exits 4 or has a peak resident set within N. docs/memory.md tells the same to users.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace voxnav {

/// Physical memory of this machine in bytes (0 when unknown).
[[nodiscard]] std::size_t physicalMemoryBytes();

/// The current budget in bytes of the whole process's resident set.
[[nodiscard]] std::size_t memoryLimit();
/// Sets the budget; 0 restores the default (75% of physical memory).
void setMemoryLimit(std::size_t bytes);

/// Requests smaller than this (1 MiB) are checked against the limit alone, without reading the
/// resident set: not worth a system call, and they show in the resident set at the next large check.
inline constexpr std::size_t kSmallRequestBytes = std::size_t{1} << 20;

/// Refuses an allocation of `bytes` that would take the process over the budget, before it is made:
/// MemoryLimitError("<what> needs N MB, more than the memory limit of L") when bytes alone exceed
/// the limit, MemoryLimitError("<what> needs N MB more, and the process already uses U MB: over the
/// memory limit of L") when residentBytes() + bytes does (after returning free heap to the system).
/// \param[in] bytes what the caller is about to allocate and fill (checkedBytes() computes it)
/// \param[in] what  names the buffer in the message, e.g. "a grid of 220 x 252 x 104 voxels ..."
void requireMemory(std::size_t bytes, const std::string& what);

/// elementCount * elementSize, throwing MemoryLimitError on overflow instead of wrapping.
[[nodiscard]] std::size_t checkedBytes(std::size_t elementCount, std::size_t elementSize, const std::string& what);

/// Parses "512M", "2G", "1.5GiB", "800000000" (bytes) into bytes. Throws std::invalid_argument.
[[nodiscard]] std::size_t parseByteSize(const std::string& text);
/// "1.23 GB" style, powers of 1024 (MiB / GiB printed as MB / GB as tools commonly do).
[[nodiscard]] std::string formatBytes(std::size_t bytes);

/// Peak resident set size of this process in bytes (Linux: VmHWM), 0 when unknown.
[[nodiscard]] std::size_t peakResidentBytes();
/// Current resident set size of this process in bytes (Linux: /proc/self/statm), 0 when unknown.
[[nodiscard]] std::size_t residentBytes();

/// The whole 2 MiB pages inside [begin, begin + bytes), as [first, last) addresses (first == last:
/// none), which adviseHugePages() hands to the kernel.
struct AddressSpan {
  std::uintptr_t first = 0, last = 0;
};
[[nodiscard]] AddressSpan hugePageSpan(std::uintptr_t begin, std::size_t bytes);

/// Asks the kernel to back [data, data + bytes) with transparent huge pages where it is 2 MiB
/// aligned (Linux madvise MADV_HUGEPAGE; nothing elsewhere, and nothing for small ranges). For a
/// large buffer that is written next (a scan's points, a beam map): one fault per 2 MiB instead of
/// one per 4 KiB page. Only a hint: the contents and the result are the same either way.
void adviseHugePages(void* data, std::size_t bytes);

/// Keeps the memory the process frees for its next allocations instead of handing it back to the
/// kernel (glibc: blocks of any size from the heap rather than from mappings of their own, and the
/// heap never trimmed; what jemalloc and tcmalloc do by default). For programs that handle large
/// inputs one after another, a scan at a time: a buffer freed after one scan then backs the same
/// buffer of the next, where a fresh mapping costs a page fault per 4 KiB page written, which on a
/// virtual machine is dear (docs/benchmarks.md: `voxnav carve` of seven terrestrial scans made 482 k
/// faults instead of 117 k, and its projection carving took 8.2 s instead of 3.6 s). The price: the
/// resident memory stays at its peak, plus the heap's fragmentation (12 % more peak there). Call
/// once at the start of main, before any thread. No effect with another C library.
void retainFreedMemory();

/// v.resize(n, fill...) with its new storage advised for huge pages before anything is written to
/// it (reserve, adviseHugePages, resize). For the buffers of a scan: tens of megabytes each.
template <class T, class Alloc, class... Fill>
void resizeOnHugePages(std::vector<T, Alloc>& v, std::size_t n, const Fill&... fill) {
  v.reserve(n);
  adviseHugePages(v.data(), v.capacity() * sizeof(T));
  v.resize(n, fill...);
}

}  // namespace voxnav
