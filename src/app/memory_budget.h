// Sizes are checked before allocating: a command that would need more memory than
// --max-memory (default: half of physical RAM) refuses with what it needs, which input
// asked for it and what to do, instead of dying in std::bad_alloc.
#pragma once
#include <cstdint>
#include <string>

namespace gt::app {

uint64_t physicalMemoryBytes();  // 0 if unknown

// "--max-memory" text: bytes, or a number with K, M, G or T (powers of 1024). Empty: the
// default (half of physical RAM; 4 GiB if unknown).
uint64_t parseMemoryBudget(const std::string& flag, const std::string& text);

// "12.3 GiB".
std::string formatBytes(double bytes);

// Throws CommandError "<what> needs <n>, more than --max-memory <budget>; <hint>" when
// needed > budget.
void requireMemory(double needed, uint64_t budget, const std::string& what, const std::string& hint);

}  // namespace gt::app
