// The cell cache's arena is a ring (impulse_cache.h): when it fills, the oldest records
// are overwritten and the recent ones stay, and every lookup gives the generated values
// whatever was overwritten. The sub-box slots keep a plane row's sub-boxes for the next
// rows.
#include <gtest/gtest.h>

#include <cstring>
#include <thread>

#include "noise/impulse_cache.h"

using gabor::detail::CellCache;
using gabor::detail::CellImpulses;
using gabor::detail::kCellFields;

namespace {

// Cells of 8192 impulses take 8192 x 8 floats, 1/32 of the arena (the largest a cell may
// be and still be cached is 1/16), so 32 fill it. Every value is a function of the cell
// and the impulse, so a wrong record cannot pass for a regenerated one.
constexpr std::size_t kImpulses = 8192;
static_assert(kImpulses * kCellFields * 32 == CellCache::kArenaFloats, "32 cells per lap");

float value(int32_t i, int32_t j, std::size_t m, unsigned field) {
  return float(i) * 1000.0f + float(j) * 100.0f + float(m % 97) + 0.125f * float(field);
}

// Cell number c: all 48 in one 8x8x8 block of the table, so none shares a table slot.
int32_t ci(int c) { return c % 8; }
int32_t cj(int c) { return c / 8; }

// Looks cell c up; true when it was a hit. Checks every value either way.
bool lookUp(CellCache& cache, int c) {
  const uint64_t hits = cache.hits();
  const int32_t i = ci(c), j = cj(c);
  const CellImpulses r = cache.get(7, i, j, 0, [&](auto&& reserve) {
    const auto sink = reserve(kImpulses);
    for (std::size_t m = 0; m < kImpulses; ++m)
      sink.put(m, value(i, j, m, 0), value(i, j, m, 1), value(i, j, m, 2), value(i, j, m, 3), value(i, j, m, 4),
               value(i, j, m, 5), value(i, j, m, 6), value(i, j, m, 7));
  });
  EXPECT_EQ(r.count, kImpulses);
  for (unsigned f = 0; f < kCellFields; ++f)
    for (std::size_t m = 0; m < kImpulses; m += 61) {
      EXPECT_EQ(r.data[f * r.stride + m], value(i, j, m, f)) << "cell " << c << " field " << f << " impulse " << m;
      if (r.data[f * r.stride + m] != value(i, j, m, f)) return false;
    }
  return cache.hits() > hits;
}

}  // namespace

TEST(CellCache, ArenaOverwritesItsOldestCellsWhenFull) {
  CellCache cache;
  for (int c = 0; c < 48; ++c) EXPECT_FALSE(lookUp(cache, c)) << "cell " << c << " generated once";
  // 48 cells written, 32 fit: cells 16..47 are whole, 0..15 were overwritten. (Emptying
  // the whole arena when it filled kept only 32..47.)
  EXPECT_TRUE(lookUp(cache, 47));
  EXPECT_TRUE(lookUp(cache, 20));
  EXPECT_TRUE(lookUp(cache, 16));
  EXPECT_FALSE(lookUp(cache, 15));  // regenerated, with the right values (checked inside)
  EXPECT_FALSE(lookUp(cache, 0));
  // Those two regenerations took the places of the two oldest, 16 and 17; 18 is still
  // there (and a hit writes nothing).
  EXPECT_TRUE(lookUp(cache, 18));
  EXPECT_TRUE(lookUp(cache, 0));
  EXPECT_FALSE(lookUp(cache, 16));
}

// A 512-px row of the bench plane asks for ~88 sub-boxes (quarter cells of one frame, their
// boxes sliding along x), each for ~6 points in a row, and the next rows ask for them
// again. Built on a second request (the doorkeeper), nearly all must still be there a row
// later: with 32 sets of 8 ways, the expected number lost (every key of a set asked to hold
// more than 8: LRU) is ~0.3 (simulated over 200 rows; the 128 direct-mapped slots this
// replaced kept ~72 %, 64 sets of 4 ~95 %). Each sub-box is marked built as subBox() marks
// it.
TEST(SubNeighbourhood, KeepsARowOfSubBoxes) {
  using gabor::detail::Neighbourhood;
  using gabor::detail::SubKey;
  constexpr int kRow = 88, kPoints = 6;
  const float frame[9] = {0, 0, 1, 1, 0, 0, 0, 1, 0};
  int built = 0, kept = 0, boxOnly = 0;
  std::thread([&] {  // fresh thread-local slots
    for (int row = 0; row < 2; ++row)
      for (int x = 0; x < kRow; ++x)
        for (int point = 0; point < kPoints; ++point) {
          const int cell = x / 4;
          const int32_t lo[3] = {cell - 1, -1, -1}, hi[3] = {cell + 1, 1, 1};
          SubKey key;
          key.at[0] = cell, key.at[3] = x % 4;
          std::memcpy(key.frame, frame, sizeof frame);
          Neighbourhood* s = gabor::detail::threadSubNeighbourhood(42, lo, hi, key);
          if (row == 1 && point == 0) kept += s && s->valid;
          if (!s) {
            boxOnly += row == 1;
            continue;  // the caller takes the whole box
          }
          if (s->valid) continue;
          s->id = 42;  // what surfaceSubCull and subBox() set
          for (int a = 0; a < 3; ++a) s->lo[a] = lo[a], s->hi[a] = hi[a];
          s->sub = key;
          s->valid = true;
          built += row == 0;
        }
  }).join();
  EXPECT_EQ(built, kRow) << "one build per sub-box in the first row";
  EXPECT_GE(kept, kRow - 3) << "sub-boxes lost to collisions in one row";
  EXPECT_LE(boxOnly, 3) << "second-row points that got no sub-box";
}
