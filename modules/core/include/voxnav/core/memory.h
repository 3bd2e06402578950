#pragma once
/// \file memory.h
/// \brief The memory budget: large grids are checked against it *before* they are allocated.
///
/// The budget is process-wide (like a ulimit): the command line sets it from `--max-memory`,
/// the default is 75% of physical memory. Every DenseGrid allocation calls
/// requireMemory(), so an oversized model is refused with the size it needed, instead of being
/// killed by the OOM killer half-way through a run.

#include <cstddef>
#include <string>

namespace voxnav {

/// Physical memory of this machine in bytes (0 when unknown).
[[nodiscard]] std::size_t physicalMemoryBytes();

/// The current budget in bytes for a single allocation of grid data.
[[nodiscard]] std::size_t memoryLimit();
/// Sets the budget; 0 restores the default (75% of physical memory).
void setMemoryLimit(std::size_t bytes);

/// Throws MemoryLimitError("<what> needs N MB, limit is M MB") when bytes > memoryLimit().
void requireMemory(std::size_t bytes, const std::string& what);

/// elementCount * elementSize, throwing MemoryLimitError on overflow instead of wrapping.
[[nodiscard]] std::size_t checkedBytes(std::size_t elementCount, std::size_t elementSize, const std::string& what);

/// Parses "512M", "2G", "1.5GiB", "800000000" (bytes) into bytes. Throws std::invalid_argument.
[[nodiscard]] std::size_t parseByteSize(const std::string& text);
/// "1.23 GB" style, powers of 1024 (MiB / GiB printed as MB / GB as tools commonly do).
[[nodiscard]] std::string formatBytes(std::size_t bytes);

/// Peak resident set size of this process in bytes (Linux: VmHWM), 0 when unknown.
[[nodiscard]] std::size_t peakResidentBytes();

}  // namespace voxnav
