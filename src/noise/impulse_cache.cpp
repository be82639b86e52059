#include "noise/impulse_cache.h"

#include <atomic>

namespace gabor::detail {

uint64_t newLayerId() {
  static std::atomic<uint64_t> next{1};
  return next.fetch_add(1, std::memory_order_relaxed);
}

CellCache::CellCache() : table_(kSlots), arena_(kArenaFloats) {}

CellImpulses CellCache::allocate(Entry& e, uint64_t id, int32_t i, int32_t j, int32_t k, std::size_t n) {
  const std::size_t stride = strideOf(n), need = stride * kCellFields;
  if (need > kArenaFloats / 16) {
    // A cell this dense (thousands of impulses) is not cached: it would crowd out the rest.
    overflow_.resize(need);
    return {overflow_.data(), n, stride};
  }
  if (used_ + need > kArenaFloats) {  // full: forget everything at once (O(1))
    ++epoch_;
    used_ = 0;
  }
  e = Entry{id, i, j, k, epoch_, uint32_t(used_), uint32_t(n)};
  used_ += need;
  return {arena_.data() + e.begin, n, stride};
}

CellCache& threadCellCache() {
  thread_local CellCache cache;
  return cache;
}

Neighbourhood& threadNeighbourhood(uint64_t id, const int32_t lo[3]) {
  // 64 layers x 4 ways: a layer's boxes map to 4 slots by a hash of the box, so a tile's
  // coherent camera hits keep their box while bounce hits take the others, and a layer
  // rewrites the same few slots (warm in cache) rather than 256 cold ones. Each slot grows
  // to the largest box it held (a few hundred impulses); a collision costs a rebuild.
  thread_local Neighbourhood slots[256];
  uint64_t h = uint64_t(uint32_t(lo[0])) * 0xC2B2AE3D27D4EB4Full;
  h ^= uint64_t(uint32_t(lo[1])) * 0x165667B19E3779F9ull;
  h ^= uint64_t(uint32_t(lo[2])) * 0x27D4EB2F165667C5ull;
  return slots[((id & 63u) << 2) | ((h >> 40) & 3u)];
}

}  // namespace gabor::detail
