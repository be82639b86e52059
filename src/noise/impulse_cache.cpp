#include "noise/impulse_cache.h"

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <new>
#include <type_traits>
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

CellCache::CellCache()
    : table_(static_cast<Entry*>(std::calloc(kSlots, sizeof(Entry)))), arena_(new float[kArenaFloats + kShortCell]) {
  static_assert(std::is_trivially_copyable_v<Entry> && std::is_trivially_destructible_v<Entry>,
                "entries live in calloc'd memory");
  if (!table_) throw std::bad_alloc();
}

CellImpulses CellCache::store(Entry& e, uint64_t id, int32_t i, int32_t j, int32_t k, std::size_t n) {
  const std::size_t stride = strideOf(n), need = stride * kCellFields;
  // A cell this dense (thousands of impulses) is not cached, it would crowd out the rest:
  // its records stay in scratch until the next miss.
  if (need > kArenaFloats / 16) return {scratch_.data(), n, chunkStride(n)};
  // A record is contiguous: one that would run past the arena's end starts the next lap.
  const uint64_t offset = head_ & (kArenaFloats - 1);
  if (offset + need > kArenaFloats) head_ += kArenaFloats - offset;
  const uint64_t start = head_;
  head_ += need;
  e = Entry{id, i, j, k, uint32_t(n), start + 1};
  float* dst = records(e);
  const std::size_t from = chunkStride(n);
  for (unsigned f = 0; f < kCellFields; ++f)
    std::memcpy(dst + f * stride, scratch_.data() + f * from, stride * sizeof(float));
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

Neighbourhood* threadSubNeighbourhood(uint64_t id, const int32_t lo[3], const int32_t hi[3], const SubKey& sub) {
  // Per layer group, kSets x kWays sub-boxes, the set picked by a hash of (box, sub-box,
  // frame), LRU within it, and a doorkeeper of recent misses' tags: a sub-box is built on
  // its second request. A far pixel's samples rotate over more sub-boxes than a few LRU
  // ways held (and its box changes between samples, which the older "same box as the
  // last request" rule took for a lone point: 16 % of the study's calls culled the whole
  // box); a curved surface's every sample has its own frame, is never seen twice and pays
  // a hash and a compare. A 512-px row of the bench plane has ~88 sub-boxes, reused by the
  // next ~6 rows: 128 direct-mapped slots lost half of them to collisions (3.4x the
  // builds of a perfect cache, each also rebuilding its box); 32 sets of 8 ways keep them
  // (LRU loses every key of an overfull set: 64 sets of 4 lose ~4 of 88 keys, 32 of 8
  // ~0.3, simulated over 200 rows).
  constexpr unsigned kSets = 32, kWays = 8, kSeen = 256;
  // A set's hashes and last uses sit in two cache lines of their own: a miss (every sample
  // of a curved surface) scans them, not 8 slots' headers 368 bytes apart.
  struct Group {
    std::unique_ptr<Neighbourhood[]> slots;  // allocated by a layer's first build
    std::unique_ptr<uint64_t[]> tags, used;  // per slot: the hash of its key (0: none), last use
    Neighbourhood* last = nullptr;           // the slot returned last (most points ask for it again)
    uint64_t clock = 0;
    uint32_t seen[kSeen] = {};
  };
  thread_local Group groups[64];
  Group& g = groups[id & 63u];
  const auto holds = [&](const Neighbourhood& s) {
    return s.valid && s.sub == sub && s.id == id && s.lo[0] == lo[0] && s.lo[1] == lo[1] && s.lo[2] == lo[2] &&
           s.hi[0] == hi[0] && s.hi[1] == hi[1] && s.hi[2] == hi[2];
  };
  if (g.last && holds(*g.last)) return g.last;
  // Independent multiplies (no chain): a cache index and tag, not a checksum.
  const auto pair = [](int32_t x, int32_t y) { return uint64_t(uint32_t(x)) | uint64_t(uint32_t(y)) << 32; };
  const auto fpair = [&](int k) { return uint64_t(sub.frame[k]) | uint64_t(sub.frame[k + 1]) << 32; };
  uint64_t h = id * 0x9E3779B97F4A7C15ull + pair(sub.at[0], sub.at[1]) * 0xC2B2AE3D27D4EB4Full +
               pair(sub.at[2], sub.at[3]) * 0x165667B19E3779F9ull + pair(lo[0], lo[1]) * 0xD6E8FEB86659FD93ull +
               pair(lo[2], hi[0]) * 0xFF51AFD7ED558CCDull + pair(hi[1], hi[2]) * 0xC4CEB9FE1A85EC53ull +
               fpair(0) * 0xA0761D6478BD642Full + fpair(2) * 0xE7037ED1A0B428DBull +
               fpair(4) * 0x8EBC6AF09C88C6E3ull + fpair(6) * 0x589965CC75374CC3ull +
               uint64_t(sub.frame[8]) * 0x1D8E4E27C47D124Full;
  // splitmix64's finaliser: the sum is linear in the key, and a row's keys step by
  // constants; half of it (one multiply) left a row's 88 keys in 21 of 32 sets.
  h ^= h >> 30;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 27;
  h *= 0x94D049BB133111EBull;
  h ^= h >> 31;
  h |= 1u;  // never 0, an empty slot's tag
  const unsigned first = (unsigned(h >> 40) % kSets) * kWays;
  unsigned victim = first;
  if (g.slots) {
    ++g.clock;
    for (unsigned w = first; w < first + kWays; ++w) {
      if (g.tags[w] == h && holds(g.slots[w])) {
        g.used[w] = g.clock;
        return g.last = &g.slots[w];
      }
      if (g.used[w] < g.used[victim]) victim = w;  // never used: 0
    }
  }
  const uint32_t tag = uint32_t(h >> 32) | 1u;  // never 0, an empty entry
  uint32_t& seen = g.seen[unsigned(h >> 8) % kSeen];
  if (seen != tag) {  // the first request: maybe alone in its sub-box
    seen = tag;
    return nullptr;
  }
  if (!g.slots) {
    g.slots = std::make_unique<Neighbourhood[]>(kSets * kWays);
    g.tags = std::make_unique<uint64_t[]>(kSets * kWays);  // value-initialised: zero
    g.used = std::make_unique<uint64_t[]>(kSets * kWays);
  }
  g.tags[victim] = h, g.used[victim] = ++g.clock;
  g.last = &g.slots[victim];
  g.last->valid = false;
  return g.last;
}

}  // namespace gabor::detail
