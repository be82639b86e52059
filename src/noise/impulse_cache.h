// Impulse caching for surface and solid noise. A cell's impulses are a pure function of
// its seed (Sec. 4), so they are generated once into struct-of-arrays records and reused
// by the following points: consecutive hits of a tile share most of their cells.
//
// Two thread-local levels, both bounded:
//   CellCache      (layer, cell) -> the cell's impulses; direct-mapped table over a fixed
//                  arena, a ring whose oldest records are overwritten when it fills.
//   Neighbourhood  the impulses of a box of cells concatenated (four slots per
//                  layer, picked by box), so a point's candidates sit in
//                  contiguous arrays for the vector loops. Rebuilt from CellCache only
//                  when the box changes.
// Values never depend on the caches' state: a record is what generation would give, and
// a point's candidates are visited in the same (cell, draw) order whatever is cached.
#pragma once
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace gabor::detail {

// Fields of an impulse record. Ci..Ck: the cell's integer coordinates (as floats);
// Ux..Uz: position in the cell, [0, 1); WK: weight times K; F0: frequency; O1..O3:
// orientation (a 3D unit direction, or cos w0, sin w0).
enum Field : unsigned { kCi, kCj, kCk, kUx, kUy, kUz, kWK, kF0, kO1, kO2, kO3, kFieldCount };
constexpr unsigned kCellFields = kFieldCount - kUx;  // what a cell's generator writes

// Where a generator writes a cell's impulses, straight into the cache's arena: field k
// (from kUx) of impulse m at data[(k - kUx) * stride + m].
struct CellSink {
  float* data;
  std::size_t stride;
  void put(std::size_t m, float ux, float uy, float uz, float wK, float F0, float o1, float o2, float o3) const {
    const float v[kCellFields] = {ux, uy, uz, wK, F0, o1, o2, o3};
    for (unsigned k = 0; k < kCellFields; ++k) data[k * stride + m] = v[k];
  }
};

// A cell's impulses: field k (from kUx) of impulse m at data[(k - kUx) * stride + m].
// Generation writes whole blocks of kChunk lanes (into scratch); the arena keeps each
// field rounded up to kCopy floats only, the groups neighbourhoods copy in. (At kChunk,
// a fine layer's cell of ~4 impulses took 512 bytes over 8 cache lines; now 128 over 2:
// 4x the cells fit in the arena and a rebuild reads a quarter of the lines.)
constexpr std::size_t kChunk = 16;
constexpr std::size_t kCopy = 4;
// Neighbourhoods copy at least this many floats per field of every cell: reads run past a
// shorter field into the next one (or the arena's slack).
constexpr std::size_t kShortCell = 2 * kCopy;
struct CellImpulses {
  const float* data;
  std::size_t count, stride;
};

// A fresh id per noise layer (never reused): the caches' keys.
uint64_t newLayerId();

// The caches' key for a layer whose cells are drawn from `key`: the bytes of everything its
// records and neighbourhoods depend on (LayerKey). Layers with equal bytes share one id, in
// any noise object: scenes often drive two slots from the same layers (colour and bump,
// colour and roughness), and with one id their cells are cached once and the neighbourhood
// the first slot builds at a hit serves the second. Values cannot change: a record is a
// pure function of its key and cell. A SharedLayer counts the live layers holding its id:
// only while there are two is a layer's last cull worth keeping (LaneScratch::culled).
class SharedLayer {
 public:
  SharedLayer() = default;
  explicit SharedLayer(const std::string& key);
  SharedLayer(const SharedLayer& o);
  SharedLayer& operator=(const SharedLayer& o);
  ~SharedLayer();
  uint64_t id() const { return id_; }
  bool shared() const { return users_ && users_->load(std::memory_order_relaxed) > 1; }

 private:
  uint64_t id_ = 0;
  std::atomic<int>* users_ = nullptr;  // a registry entry's count (entries never move)
};

// Appends the bytes of trivially copyable values (ints, floats, padding-free structs).
struct LayerKey {
  std::string bytes;
  explicit LayerKey(char kind) : bytes(1, kind) {}
  template <class T>
  LayerKey& add(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>, "a key holds plain bytes");
    bytes.append(reinterpret_cast<const char*>(&v), sizeof(T));
    return *this;
  }
};

class CellCache {
 public:
  // Sized for a scene's working set (random bounce hits too), not just a tile's: a miss
  // regenerates a cell, which costs far more than a trip to L3.
  static constexpr unsigned kSlots = 1u << 16;           // direct-mapped entries (2.5 MiB)
  static constexpr std::size_t kArenaFloats = 1u << 21;  // 8 MiB of records, ~260k impulses
  static_assert((kArenaFloats & (kArenaFloats - 1)) == 0, "a power of two: ring positions by mask");

  CellCache();
  // The impulses of cell (i, j, k) of layer `id`. On a miss `gen(reserve)` generates
  // them: it draws the count n, calls reserve(n) for a CellSink and fills it.
  template <class Gen>
  CellImpulses get(uint64_t id, int32_t i, int32_t j, int32_t k, Gen&& gen) {
    Entry& e = table_[slot(id, i, j, k)];
    if (holds(e, id, i, j, k)) {
      ++hits_;
      return {records(e), e.count, strideOf(e.count)};
    }
    ++misses_;
    std::size_t n = 0;
    gen([&](std::size_t count) {
      n = count;
      const std::size_t need = chunkStride(count) * kCellFields;
      if (scratch_.size() < need) scratch_.resize(need);
      return CellSink{scratch_.data(), chunkStride(count)};
    });
    return store(e, id, i, j, k, n);
  }
  // Starts loading what get() will read: the cell's table entry, and with `records` (once
  // the entry is likely in) the records of a cached cell. A rebuild's lookups are
  // independent, so issuing all loads first overlaps their trips to L3.
  void prefetchEntry(uint64_t id, int32_t i, int32_t j, int32_t k) const {
    __builtin_prefetch(&table_[slot(id, i, j, k)]);
  }
  void prefetchRecords(uint64_t id, int32_t i, int32_t j, int32_t k) const {
    const Entry& e = table_[slot(id, i, j, k)];
    if (!holds(e, id, i, j, k)) return;
    const char* p = reinterpret_cast<const char*>(records(e));
    const std::size_t bytes = strideOf(e.count) * kCellFields * sizeof(float);
    for (std::size_t b = 0; b < bytes; b += 64) __builtin_prefetch(p + b);
  }
  uint64_t hits() const { return hits_; }
  uint64_t misses() const { return misses_; }

 private:
  // The arena is a ring: records are written at an ever-growing position head_, at
  // head_ mod kArenaFloats, and one written at `start` is whole while head_ <= start +
  // kArenaFloats. So when it fills, the oldest cells are the ones overwritten, not every
  // cell at once (which made granite regenerate its whole working set six times a render).
  struct Entry {
    uint64_t id = 0;
    int32_t i = 0, j = 0, k = 0;
    uint32_t count = 0;
    uint64_t stamp = 0;  // start + 1; 0: never stored
  };
  bool holds(const Entry& e, uint64_t id, int32_t i, int32_t j, int32_t k) const {
    return e.stamp != 0 && head_ <= e.stamp - 1 + kArenaFloats && e.id == id && e.i == i && e.j == j && e.k == k;
  }
  float* records(const Entry& e) const { return arena_.get() + ((e.stamp - 1) & (kArenaFloats - 1)); }
  static std::size_t strideOf(std::size_t n) { return (n + kCopy - 1) / kCopy * kCopy; }
  static std::size_t chunkStride(std::size_t n) { return (n + kChunk - 1) / kChunk * kChunk; }
  // Neighbouring cells get neighbouring entries (8x8x8 blocks of cells in 512 consecutive
  // entries), so a box's lookups touch few cache lines; blocks are spread by a hash.
  static unsigned slot(uint64_t id, int32_t i, int32_t j, int32_t k) {
    const unsigned local = (uint32_t(i) & 7u) | ((uint32_t(j) & 7u) << 3) | ((uint32_t(k) & 7u) << 6);
    uint64_t h = id * 0x9E3779B97F4A7C15ull;
    h ^= uint64_t(uint32_t(i) >> 3) * 0xC2B2AE3D27D4EB4Full;
    h ^= uint64_t(uint32_t(j) >> 3) * 0x165667B19E3779F9ull;
    h ^= uint64_t(uint32_t(k) >> 3) * 0x27D4EB2F165667C5ull;
    return ((unsigned(h >> 40) << 9) | local) & (kSlots - 1);
  }
  // Packs the n impulses generated in scratch_ into the arena (or leaves them there).
  CellImpulses store(Entry& e, uint64_t id, int32_t i, int32_t j, int32_t k, std::size_t n);

  // Both from the allocator untouched (calloc and new[] of this size map fresh pages):
  // zero-filling 10 MiB per thread cost a short render ~7 ms in page faults, and most
  // pages of a small render's caches are never used. Zero bytes are an Entry that is
  // never valid (stamp 0).
  struct Free {
    void operator()(void* p) const { std::free(p); }
  };
  std::unique_ptr<Entry[], Free> table_;
  std::unique_ptr<float[]> arena_;  // kArenaFloats + kShortCell: neighbourhoods' short copies read past a record
  std::vector<float> scratch_;
  uint64_t head_ = 0;
  uint64_t hits_ = 0, misses_ = 0;
};

CellCache& threadCellCache();

// The candidates of a box of cells, visited z-major, then y, then x (the order of the
// reference evaluators), each cell's impulses in draw order.
// What a sub-box neighbourhood (threadSubNeighbourhood) is of, besides its box: where the
// sub-box is (solid noise: {0, 0, 0, sub}; surface noise: the point's cell and the quarter-
// cell sub-box in it) and, for surface noise, the tangent frame (n, t, b) as bits, which its
// pre-cull assumed; zero for solid noise.
struct SubKey {
  int32_t at[4] = {0, 0, 0, 0};
  uint32_t frame[9] = {};
  // Inline word compares: asked once per layer and point (a memcmp call cost ~3 % of a
  // plane's render).
  bool sameFrame(const SubKey& o) const {
    bool same = true;
    for (int k = 0; k < 9; ++k) same &= frame[k] == o.frame[k];
    return same;
  }
  bool operator==(const SubKey& o) const {
    return at[0] == o.at[0] && at[1] == o.at[1] && at[2] == o.at[2] && at[3] == o.at[3] && sameFrame(o);
  }
};

struct Neighbourhood {
  static constexpr std::size_t kPad = 16;  // vector loops and chunk copies may touch this far past n
  uint64_t id = 0;
  int32_t lo[3] = {0, 0, 0}, hi[3] = {-1, -1, -1};
  bool valid = false;
  SubKey sub;         // a sub-box neighbourhood's sub-box (threadSubNeighbourhood)
  uint64_t used = 0;  // last use, for LRU replacement
  std::size_t n = 0;
  std::vector<float> f[kFieldCount];
  const float* field(unsigned k) const { return f[k].data(); }
};

// The thread's neighbourhood for box [lo, hi] of layer `id`: the slot that holds it, or
// else the least recently used of the layer's kWays slots (to be rebuilt). A layer keeps
// its last few boxes: a pixel's jittered samples straddle cell boundaries of fine layers
// and bounce hits interleave with camera hits, so the same handful of boxes recur.
Neighbourhood& threadNeighbourhood(uint64_t id, const int32_t lo[3], const int32_t hi[3]);

// Sub-box neighbourhoods: of a box's impulses, those that can reach the points of one
// sub-box. Solid noise: one of the eight half-cell sub-boxes of its centre cell; a sphere
// of radius r around such a point reaches ~10.5 of the box's 27 cells of volume r^3 (the
// sub-box grown by r), so its cull tests ~40 % of the candidates. Surface noise: a
// quarter-cell sub-box and one tangent frame (a plane's points share it bit for bit), whose
// cylinders reach a slab of the box (surfaceSubCull). The thread's slot for (box, sub):
// valid when built; not valid (the caller builds it) on the second request for it (a
// doorkeeper of recent misses); nullptr on the first, so scattered points (one point per
// box, or a curved surface's frames) take the whole box and pay nothing for the pre-cull.
// Asked before the box (layer id, [lo, hi]) is looked up: a valid sub-box needs no box,
// so a plane's rows, whose boxes outnumber a layer's box slots, rebuild no boxes.
Neighbourhood* threadSubNeighbourhood(uint64_t id, const int32_t lo[3], const int32_t hi[3], const SubKey& sub);

// The neighbourhood of box [lo, hi] of layer `id`, rebuilt when the slot holds another
// box; `gen(i, j, k, reserve)` generates a cell (see CellCache::get). Only the first `fields` cell fields
// (from kUx) are copied: a layer with a fixed orientation needs no O1..O3.
template <class Gen>
const Neighbourhood& neighbourhood(uint64_t id, const int32_t lo[3], const int32_t hi[3], unsigned fields, Gen&& gen) {
  Neighbourhood& h = threadNeighbourhood(id, lo, hi);
  if (h.valid) return h;
  CellCache& cache = threadCellCache();
  h.valid = false;
  h.n = 0;
  for (int32_t k = lo[2]; k <= hi[2]; ++k)
    for (int32_t j = lo[1]; j <= hi[1]; ++j)
      for (int32_t i = lo[0]; i <= hi[0]; ++i) cache.prefetchEntry(id, i, j, k);
  for (int32_t k = lo[2]; k <= hi[2]; ++k)
    for (int32_t j = lo[1]; j <= hi[1]; ++j)
      for (int32_t i = lo[0]; i <= hi[0]; ++i) cache.prefetchRecords(id, i, j, k);
  for (int32_t k = lo[2]; k <= hi[2]; ++k)
    for (int32_t j = lo[1]; j <= hi[1]; ++j)
      for (int32_t i = lo[0]; i <= hi[0]; ++i) {
        const CellImpulses c = cache.get(id, i, j, k, [&](auto&& reserve) { gen(i, j, k, reserve); });
        const std::size_t n0 = h.n, n1 = n0 + c.count;
        if (h.f[0].size() < n1 + Neighbourhood::kPad)
          for (auto& v : h.f) v.resize(2 * (n1 + Neighbourhood::kPad), 0.0f);
        // Every cell: kShortCell floats per field whatever its count, without a loop (a
        // Poisson count's loop exits cost a mispredict per field, eleven per cell), then
        // groups of kCopy floats (one SSE move) for the rest of the few longer cells. The
        // tail past n1 is overwritten by the next cell or is padding. (Whole 16-float chunks
        // stored 4x what fine layers' cells of ~4 impulses hold: the rebuilds' main cost.)
        const float cell[3] = {float(i), float(j), float(k)};
        for (unsigned a = 0; a < 3; ++a) {
          float* dst = h.f[kCi + a].data() + n0;
          for (std::size_t q = 0; q < kShortCell; ++q) dst[q] = cell[a];
          for (std::size_t m = kShortCell; m < c.count; m += kCopy)
            for (std::size_t q = 0; q < kCopy; ++q) dst[m + q] = cell[a];
        }
        for (unsigned fld = 0; fld < fields; ++fld) {
          const float* src = c.data + fld * c.stride;
          float* dst = h.f[kUx + fld].data() + n0;
          std::memcpy(dst, src, kShortCell * sizeof(float));
          for (std::size_t m = kShortCell; m < c.count; m += kCopy) std::memcpy(dst + m, src + m, kCopy * sizeof(float));
        }
        h.n = n1;
      }
  h.id = id;
  for (int a = 0; a < 3; ++a) h.lo[a] = lo[a], h.hi[a] = hi[a];
  h.valid = true;
  return h;
}

}  // namespace gabor::detail
