#include "noise/impulse_cache.h"

#include <atomic>
#include <cstring>
#include <mutex>
#include <unordered_map>

namespace gabor::detail {

uint64_t newLayerId() {
  static std::atomic<uint64_t> next{1};
  return next.fetch_add(1, std::memory_order_relaxed);
}

SharedLayer::SharedLayer(const std::string& key) {
  // One entry per distinct layer ever built (a few hundred bytes each); noise objects are
  // built at scene load, so a lock is cheap. Map nodes never move: users_ stays valid.
  struct Entry {
    uint64_t id = newLayerId();
    std::atomic<int> users{0};
  };
  static std::mutex mutex;
  static std::unordered_map<std::string, Entry> ids;
  const std::lock_guard<std::mutex> lock(mutex);
  Entry& e = ids.try_emplace(key).first->second;
  id_ = e.id;
  users_ = &e.users;
  users_->fetch_add(1, std::memory_order_relaxed);
}

SharedLayer::SharedLayer(const SharedLayer& o) : id_(o.id_), users_(o.users_) {
  if (users_) users_->fetch_add(1, std::memory_order_relaxed);
}

SharedLayer& SharedLayer::operator=(const SharedLayer& o) {
  if (this != &o) {
    if (o.users_) o.users_->fetch_add(1, std::memory_order_relaxed);
    if (users_) users_->fetch_sub(1, std::memory_order_relaxed);
    id_ = o.id_;
    users_ = o.users_;
  }
  return *this;
}

SharedLayer::~SharedLayer() {
  if (users_) users_->fetch_sub(1, std::memory_order_relaxed);
}

CellCache::CellCache() : table_(kSlots), arena_(kArenaFloats) {}

CellImpulses CellCache::store(Entry& e, uint64_t id, int32_t i, int32_t j, int32_t k, std::size_t n) {
  const std::size_t stride = strideOf(n), need = stride * kCellFields;
  // A cell this dense (thousands of impulses) is not cached, it would crowd out the rest:
  // its records stay in scratch until the next miss.
  if (need > kArenaFloats / 16) return {scratch_.data(), n, chunkStride(n)};
  if (used_ + need > kArenaFloats) {  // full: forget everything at once (O(1))
    ++epoch_;
    used_ = 0;
  }
  e = Entry{id, i, j, k, epoch_, uint32_t(used_), uint32_t(n)};
  float* dst = arena_.data() + used_;
  const std::size_t from = chunkStride(n);
  for (unsigned f = 0; f < kCellFields; ++f)
    std::memcpy(dst + f * stride, scratch_.data() + f * from, stride * sizeof(float));
  used_ += need;
  return {dst, n, stride};
}

CellCache& threadCellCache() {
  thread_local CellCache cache;
  return cache;
}

namespace {
// The slot of set[0..ways) that matches (its last use set to clock), or nullptr; victim is
// then the least recently used or an invalid slot.
template <class Match>
Neighbourhood* lruFind(Neighbourhood* set, unsigned ways, uint64_t clock, Match&& match, Neighbourhood*& victim) {
  victim = set;
  for (unsigned w = 0; w < ways; ++w) {
    Neighbourhood& h = set[w];
    if (h.valid && match(h)) {
      h.used = clock;
      return &h;
    }
    if (!h.valid || h.used < victim->used) victim = &h;
  }
  return nullptr;
}
}  // namespace

Neighbourhood& threadNeighbourhood(uint64_t id, const int32_t lo[3], const int32_t hi[3]) {
  // 64 layer groups x kWays: each slot grows to the largest box it held (a few hundred
  // impulses), so a layer's set stays small and warm in cache.
  constexpr unsigned kWays = 8;
  thread_local Neighbourhood slots[64 * kWays];
  thread_local uint64_t clock = 0;
  Neighbourhood* victim;
  Neighbourhood* h = lruFind(slots + (id & 63u) * kWays, kWays, ++clock, [&](const Neighbourhood& n) {
    return n.id == id && n.lo[0] == lo[0] && n.lo[1] == lo[1] && n.lo[2] == lo[2] && n.hi[0] == hi[0] &&
           n.hi[1] == hi[1] && n.hi[2] == hi[2];
  }, victim);
  if (h) return *h;
  victim->valid = false;
  victim->used = clock;
  return *victim;
}

Neighbourhood* threadSubNeighbourhood(const Neighbourhood& box, const SubKey& sub) {
  constexpr unsigned kWays = 4;
  thread_local Neighbourhood slots[64 * kWays];
  struct Group {
    Neighbourhood* last = nullptr;  // the slot returned last (most points ask for it again)
    uint64_t id = 0;                // the box and frame asked for last
    int32_t lo[3] = {0, 0, 0}, hi[3] = {-1, -1, -1};
    SubKey frame;
  };
  thread_local Group groups[64];
  thread_local uint64_t clock = 0;
  const unsigned group = unsigned(box.id & 63u);
  Group& g = groups[group];
  const auto sameBox = [&](const uint64_t id, const int32_t* lo, const int32_t* hi) {
    return id == box.id && lo[0] == box.lo[0] && lo[1] == box.lo[1] && lo[2] == box.lo[2] && hi[0] == box.hi[0] &&
           hi[1] == box.hi[1] && hi[2] == box.hi[2];
  };
  const auto holds = [&](const Neighbourhood& h) { return h.valid && h.sub == sub && sameBox(h.id, h.lo, h.hi); };
  if (g.last && holds(*g.last)) return g.last;
  const bool again = sameBox(g.id, g.lo, g.hi) && g.frame.sameFrame(sub);
  g.id = box.id;
  for (int k = 0; k < 3; ++k) g.lo[k] = box.lo[k], g.hi[k] = box.hi[k];
  g.frame = sub;
  Neighbourhood* victim;
  if (Neighbourhood* h = lruFind(slots + group * kWays, kWays, ++clock, holds, victim)) return g.last = h;
  if (!again) return g.last = nullptr;  // the first point in this box and frame: maybe alone in it
  victim->valid = false;
  victim->used = clock;
  return g.last = victim;
}

}  // namespace gabor::detail
