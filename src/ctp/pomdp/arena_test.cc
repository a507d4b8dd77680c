// The solvers' arenas (arena_allocator.h) behave like the vectors they replace.

#include "ctp/pomdp/arena_allocator.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ctp/pomdp/testing/arena_inspector.h"

namespace ctp::pomdp {
namespace {

struct Item {
  std::uint64_t a;
  std::uint32_t b;
  std::uint8_t c;
};

template <class A>
void check_like_vector(A& arena, std::size_t n) {
  std::vector<Item> ref;
  for (std::size_t i = 0; i < n; ++i) {
    const Item it{i * 7, static_cast<std::uint32_t>(i), static_cast<std::uint8_t>(i)};
    arena.push_back(it);
    ref.push_back(it);
    if (i % 1000 == 999) {
      arena.push_back(arena[i / 2]);  // an element of the arena itself, across a growth
      ref.push_back(ref[i / 2]);
    }
  }
  ASSERT_EQ(arena.size(), ref.size());
  EXPECT_GE(arena.capacity(), arena.size());
  for (std::size_t i = 0; i < ref.size(); ++i) {
    ASSERT_EQ(arena[i].a, ref[i].a) << i;
    ASSERT_EQ(arena[i].b, ref[i].b) << i;
    ASSERT_EQ(arena[i].c, ref[i].c) << i;
  }
  arena.resize(ref.size() / 3);
  ref.resize(ref.size() / 3);
  arena.shrink_to(0);
  EXPECT_GE(arena.capacity(), arena.size());
  for (std::size_t i = 0; i < ref.size(); ++i) ASSERT_EQ(arena[i].a, ref[i].a) << i;
  arena.resize(ref.size() + 5);
  EXPECT_EQ(arena[ref.size() + 4].a, 0U);  // value-initialised
  A other;
  other.push_back(Item{1, 2, 3});
  arena.swap(other);
  EXPECT_EQ(arena.size(), 1U);
  EXPECT_EQ(other.size(), ref.size() + 5);
  arena.clear();
  EXPECT_TRUE(arena.empty());
}

TEST(Arena, ChunkedArenaCrossesChunksWithoutMovingElements) {
  ChunkedArena<Item> a;
  const std::size_t n = 3 * ChunkedArena<Item>::kPerChunk + 17;
  check_like_vector(a, n);
  ChunkedArena<Item> b;
  b.push_back(Item{5, 6, 7});
  const Item* first = &b[0];
  for (std::size_t i = 0; i < 2 * ChunkedArena<Item>::kPerChunk; ++i) b.push_back(Item{i, 0, 0});
  EXPECT_EQ(first, &b[0]);  // growth moved nothing
  EXPECT_LE(ChunkedArena<Item>::kPerChunk * sizeof(Item), std::size_t{4} << 20U);
  // Emptied, every chunk can be given back (the destructor does the same).
  b.clear();
  b.shrink_to(0);
  EXPECT_EQ(b.capacity(), 0U);
}

TEST(Arena, ChunkedArenaGivesBackItsOldestChunksAndKeepsTheRestInPlace) {
  using A = ChunkedArena<Item>;
  constexpr std::size_t kPer = A::kPerChunk;
  A a;
  for (std::size_t i = 0; i < 3 * kPer + 10; ++i) a.push_back(Item{i, 0, 0});
  const Item* kept = &a[2 * kPer + 5];
  a.release_before(2 * kPer + 5);  // two whole chunks lie below; the third is in use
  EXPECT_EQ(a.front(), 2 * kPer);
  EXPECT_EQ(a.held_capacity(), 2 * kPer);
  EXPECT_EQ(a.capacity(), 4 * kPer);
  EXPECT_EQ(&a[2 * kPer + 5], kept);
  EXPECT_EQ(a[2 * kPer + 5].a, 2 * kPer + 5);
  a.release_before(2 * kPer + 7);  // nothing more lies wholly below
  EXPECT_EQ(a.front(), 2 * kPer);
  for (std::size_t i = 0; i < kPer; ++i) a.push_back(Item{7, 7, 7});  // growth past the end
  EXPECT_EQ(a.size(), 4 * kPer + 10);
  EXPECT_EQ(a[4 * kPer + 9].a, 7U);
  EXPECT_EQ(a[3 * kPer + 9].a, 3 * kPer + 9);
  A b;
  b.swap(a);  // the released range goes with the chunks
  EXPECT_EQ(b.front(), 2 * kPer);
  EXPECT_EQ(a.front(), 0U);
  const Item* moved = &b[3 * kPer + 9];
  EXPECT_THROW(b.resize(kPer), std::logic_error);  // below the released range
  b.drop_front();  // renumbered from 0, nothing moved in memory
  EXPECT_EQ(b.front(), 0U);
  EXPECT_EQ(b.size(), 2 * kPer + 10);
  EXPECT_EQ(&b[kPer + 9], moved);
  EXPECT_EQ(b[kPer + 9].a, 3 * kPer + 9);
  EXPECT_EQ(b[5].a, 2 * kPer + 5);
  EXPECT_EQ(b.held_capacity(), b.capacity());
  b.resize(kPer + 10);
  b.release_before(b.size());
  EXPECT_EQ(b.front(), kPer);
  b.clear();  // index 0 is usable again, on the chunks still held
  EXPECT_EQ(b.front(), 0U);
  EXPECT_EQ(b.held_capacity(), b.capacity());
  b.push_back(Item{4, 5, 6});
  EXPECT_EQ(b[0].b, 5U);
  b.release_before(1);  // less than a chunk: nothing to give back
  EXPECT_EQ(b.front(), 0U);
}

TEST(Arena, TrivialArenaGrowsByRealloc) {
  TrivialArena<Item> a;
  check_like_vector(a, 300000);
  TrivialArena<Item> b;
  b.assign(5, Item{9, 9, 9});
  TrivialArena<Item> c(b);
  EXPECT_EQ(c.size(), 5U);
  EXPECT_EQ(c[4].a, 9U);
}

TEST(Arena, TrivialArenaMovesBetweenHeapAndMappedBlocks) {
  // 1 MiB is where a block becomes a mapping of its own: grow across it, copy a mapped arena,
  // shrink it back onto the heap, and empty it; every element survives each move.
  constexpr std::size_t kBig = 3 * (std::size_t{1} << 20U) / sizeof(Item);
  TrivialArena<Item> a;
  for (std::size_t i = 0; i < kBig; ++i) a.push_back(Item{i, static_cast<std::uint32_t>(i), 1});
  ASSERT_GE(a.capacity() * sizeof(Item), std::size_t{1} << 20U);
  TrivialArena<Item> copy(a);
  ASSERT_EQ(copy.size(), kBig);
  a.resize(100);
  a.shrink_to(0);  // back below 1 MiB: onto the heap
  EXPECT_LT(a.capacity() * sizeof(Item), std::size_t{1} << 20U);
  for (std::size_t i = 0; i < 100; ++i) ASSERT_EQ(a[i].a, i) << i;
  for (std::size_t i = 0; i < kBig; i += 977) ASSERT_EQ(copy[i].b, i) << i;
  a.reserve(kBig);  // and mapped again
  for (std::size_t i = 0; i < 100; ++i) ASSERT_EQ(a[i].a, i) << i;
  copy.clear();
  copy.shrink_to_fit();
  EXPECT_EQ(copy.capacity(), 0U);
}

TEST(Arena, MappedArenasOfAnElementSizeThatDoesNotDivideAPageGrowAndShrink) {
  struct Odd {  // 24 bytes: 4096 is not a multiple, so capacities end inside a page
    std::uint64_t a;
    std::uint64_t b;
    std::uint64_t c;
  };
  static_assert(sizeof(Odd) == 24);
  TrivialArena<Odd> a;
  const std::size_t n = 5 * (std::size_t{1} << 20U) / sizeof(Odd) + 7;  // about 5 MiB
  for (std::size_t i = 0; i < n; ++i) a.push_back(Odd{i, 2 * i, 3 * i});
  a.resize(n / 2);
  a.shrink_to(0);  // mapped to a smaller mapping
  EXPECT_GE(a.capacity() * sizeof(Odd), std::size_t{1} << 20U);
  for (std::size_t i = 0; i < n / 2; i += 101) ASSERT_EQ(a[i].c, 3 * i) << i;
  for (std::size_t i = n / 2; i < n; ++i) a.push_back(Odd{i, 0, 7});  // and grown again
  for (std::size_t i = 0; i < n / 2; i += 101) ASSERT_EQ(a[i].b, 2 * i) << i;
  for (std::size_t i = n / 2; i < n; i += 101) ASSERT_EQ(a[i].c, 7U) << i;
  TrivialArena<Odd> moved(std::move(a));
  EXPECT_EQ(moved.size(), n);
  EXPECT_EQ(moved[n - 1].a, n - 1);
}

TEST(Arena, FreedLargeBlocksAreReusedWithinTheCachesLimit) {
  BlockCache& cache = BlockCache::instance();
  const std::size_t limit = cache.limit_bytes();
  cache.set_limit_bytes(0);  // start empty
  cache.set_limit_bytes(std::size_t{64} << 20U);
  const void* first = nullptr;
  {
    ChunkedArena<Item> a;
    a.push_back(Item{1, 2, 3});
    first = &a[0];
  }  // the chunk goes to the cache ...
  const std::size_t chunk_bytes = testing::inspect(cache).held_bytes();
  EXPECT_GE(chunk_bytes, ChunkedArena<Item>::kPerChunk * sizeof(Item));
  {
    ChunkedArena<Item> b;
    b.push_back(Item{4, 5, 6});
    EXPECT_EQ(&b[0], first);  // ... and comes back for the next arena
    EXPECT_EQ(testing::inspect(cache).held_bytes(), 0U);
    EXPECT_EQ(b[0].a, 4U);
  }
  // A block that does not fit makes room by freeing the oldest ones (here one of another size,
  // which nobody might ask for again).
  cache.set_limit_bytes(std::size_t{6} << 20U);
  {
    ArenaVector<std::uint32_t> big;
    big.reserve((std::size_t{5} << 20U) / sizeof(std::uint32_t));  // a 6 MiB block when rounded
  }
  EXPECT_EQ(testing::inspect(cache).held_bytes(), std::size_t{6} << 20U);
  {
    ChunkedArena<Item> d;
    d.push_back(Item{1, 1, 1});
  }
  EXPECT_EQ(testing::inspect(cache).held_bytes(), chunk_bytes);  // the 6 MiB block made way for the chunk
  // A block larger than the limit goes back to the system.
  cache.set_limit_bytes(chunk_bytes - 1);
  EXPECT_EQ(testing::inspect(cache).held_bytes(), 0U);
  {
    ChunkedArena<Item> c;
    c.push_back(Item{7, 8, 9});
  }
  EXPECT_EQ(testing::inspect(cache).held_bytes(), 0U);
  cache.set_limit_bytes(limit);
}

#if defined(__linux__) && !defined(__SANITIZE_ADDRESS__)
/// The VmFlags line of the mapping in /proc/self/smaps that holds `p` ("" if none is found).
std::string vm_flags_at(const void* p) {
  std::ifstream smaps("/proc/self/smaps");
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::uintptr_t lo = 0;
    std::uintptr_t hi = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> lo >> dash >> hi && dash == '-') {
      inside = lo <= at && at < hi;
    } else if (inside && line.rfind("VmFlags:", 0) == 0) {
      return line;
    }
  }
  return "";
}
#endif

// New large blocks get the pages BlockCache::pages() says (the kernel records the advice as the
// mapping's "nh" / "hg" flag), the default is 4 KiB pages, a change empties the cache so that no
// block of the other kind is handed out again, and a change while blocks are in use is refused.
TEST(Arena, LargeBlocksGetThePagesAskedForAndAChangeEmptiesTheCache) {
  BlockCache& cache = BlockCache::instance();
  ASSERT_EQ(cache.pages(), ArenaPages::kSmall);  // the default
  ASSERT_EQ(testing::inspect(cache).live_blocks(), 0U) << "another test left arena blocks in use";
  struct Restore {  // whatever happens below: the default pages, an empty cache, the old limit
    std::size_t limit = BlockCache::instance().limit_bytes();
    Restore() = default;
    Restore(const Restore&) = delete;
    Restore& operator=(const Restore&) = delete;
    ~Restore() {
      BlockCache& c = BlockCache::instance();
      c.set_limit_bytes(0);
      try {
        c.set_pages(ArenaPages::kSmall);
      } catch (const std::logic_error&) {  // a failed check left a block in use; nothing to undo
      }
      c.set_limit_bytes(limit);
    }
  } restore;
  cache.set_limit_bytes(0);  // start empty
  cache.set_limit_bytes(std::size_t{64} << 20U);
#if defined(__linux__)
  [[maybe_unused]] const bool thp = std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled").good();
#endif
  ArenaAllocator<char> alloc;
  const std::size_t bytes = std::size_t{4} << 20U;
  for (const ArenaPages kind : {ArenaPages::kHuge, ArenaPages::kSmall}) {
    const ArenaPages before = cache.pages();
    alloc.deallocate(alloc.allocate(bytes), bytes);  // one block in the cache
    EXPECT_EQ(testing::inspect(cache).held_bytes(), bytes);
    cache.set_pages(before);  // no change: the cache keeps it
    EXPECT_EQ(testing::inspect(cache).held_bytes(), bytes);
    char* in_use = alloc.allocate(bytes);
    EXPECT_EQ(testing::inspect(cache).live_blocks(), 1U);
    EXPECT_THROW(cache.set_pages(kind), std::logic_error);
    EXPECT_EQ(cache.pages(), before);
    alloc.deallocate(in_use, bytes);
    EXPECT_EQ(testing::inspect(cache).live_blocks(), 0U);
    cache.set_pages(kind);
    EXPECT_EQ(cache.pages(), kind);
    EXPECT_EQ(testing::inspect(cache).held_bytes(), 0U);  // freed: it had the other kind of pages
    char* fresh = alloc.allocate(bytes);
    fresh[0] = 1;
    fresh[bytes - 1] = 2;
#if defined(__linux__) && !defined(__SANITIZE_ADDRESS__)
    if (thp) {
      const std::string flags = vm_flags_at(fresh);
      EXPECT_FALSE(flags.empty()) << "no mapping in /proc/self/smaps holds the block";
      EXPECT_NE(flags.find(kind == ArenaPages::kHuge ? " hg" : " nh"), std::string::npos) << flags;
    }
#endif
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(fresh) % BlockCache::kAlignBytes, 0U);
    alloc.deallocate(fresh, bytes);
  }
  EXPECT_EQ(cache.pages(), ArenaPages::kSmall);
}

TEST(Arena, ArenaAllocatorServesLargeAndSmallBlocks) {
  ArenaVector<std::uint32_t> v;
  for (std::uint32_t i = 0; i < 3000000; ++i) v.push_back(i);
  for (std::uint32_t i = 0; i < 3000000; i += 9973) ASSERT_EQ(v[i], i);
  ArenaVector<std::uint32_t> small{1, 2, 3};
  EXPECT_EQ(small[2], 3U);
}

}  // namespace
}  // namespace ctp::pomdp
