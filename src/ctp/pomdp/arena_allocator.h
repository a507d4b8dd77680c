#pragma once
/// Allocator of the solvers' large arenas (history entries, nodes, statistics).
///
/// Blocks of at least 2 MiB are allocated 2 MiB-aligned, in sizes rounded to 2 MiB, and kept when
/// freed in a process-wide BlockCache (bounded, default 1 GiB) that hands them out again before
/// anything new is asked of the kernel: the history chunks a prune frees, or the next episode's
/// solver, reuse pages that are already mapped (they hold old data: arenas never rely on zeroed
/// memory). Smaller blocks come from std::allocator. Stateless; all instances are interchangeable.
///
/// Which pages new blocks get is a process-wide choice (ArenaPages, BlockCache::set_pages):
/// - kSmall (the default): 4 KiB pages (madvise(MADV_NOHUGEPAGE), so also where the system's THP
///   mode is "always"). Each first touch is a fault of 4 KiB, so the cost of fresh memory is
///   spread over the iterations that use it.
/// - kHuge: transparent huge pages (madvise(MADV_HUGEPAGE), effective where THP is "madvise" or
///   "always"): 512 times fewer faults, but each fault fills a whole 2 MiB page inside one
///   iteration, and its cost depends on the machine: on the 2-core virtual machine of
///   docs/solvers.md fresh huge pages arrived at about 460 MB/s (4-6 ms per 2 MiB) on one day and
///   at about 100 MB/s (up to 96 ms per 2 MiB) on another, 4 KiB pages at 2.3-2.8 GB/s (at most
///   2.3 ms per 2 MiB). At 100 ms per step the left-turn planner's decisions then overran by up
///   to 32 ms, Tag's steps by 27-87 ms at the 99th percentile, on huge pages, and by at most
///   0.7 ms (p99) on small ones (docs/solvers.md, "Page size"). Blocks the process has freed and
///   takes again from the cache are fast either way.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <new>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "ctp/common/enum_names.h"

#if defined(__linux__)
#include <sys/mman.h>
#endif

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/asan_interface.h>
#define CTP_ARENA_POISON(p, n) ASAN_POISON_MEMORY_REGION((p), (n))
#define CTP_ARENA_UNPOISON(p, n) ASAN_UNPOISON_MEMORY_REGION((p), (n))
#else
#define CTP_ARENA_POISON(p, n) ((void)(p), (void)(n))
#define CTP_ARENA_UNPOISON(p, n) ((void)(p), (void)(n))
#endif

namespace ctp::pomdp {

namespace testing {
class BlockCacheInspector;
}  // namespace testing

/// The pages of the arenas' large blocks (see the file comment).
enum class ArenaPages : std::uint8_t {
  kSmall,  ///< 4 KiB pages: fresh memory costs a little per first touch (the default)
  kHuge,   ///< transparent huge pages: fewer faults, each a whole 2 MiB page at once
};

inline constexpr NamedValue<ArenaPages> kArenaPagesNames[] = {{ArenaPages::kSmall, "small"},
                                                              {ArenaPages::kHuge, "huge"}};
constexpr std::span<const NamedValue<ArenaPages>> enum_names(ArenaPages) { return kArenaPagesNames; }
/// "small" or "huge", as reports name the kind.
[[nodiscard]] inline std::string_view to_string(ArenaPages pages) noexcept { return name_of(pages); }

/// The process-wide source of the arenas' large blocks and cache of freed ones (see the file
/// comment). Thread-safe (one mutex; it is taken once per block of 2 MiB or more, never per
/// element). Blocks are matched by exact size; the arenas' blocks come in few sizes (ChunkedArena's
/// all have one). When a block does not fit under the limit, the oldest cached blocks are freed to
/// make room, so blocks of a size nobody asks for again do not keep the others out. Under
/// AddressSanitizer a cached block is poisoned, so a use after free is still reported.
///
/// On Linux (without AddressSanitizer, which checks heap blocks only) each new block is a mapping
/// of its own, advised before its first touch: memory from the C library's heap may have been
/// touched already, or be on huge pages already, whatever the advice says afterwards.
class BlockCache {
 public:
  static constexpr std::size_t kDefaultLimitBytes = std::size_t{1} << 30U;
  static constexpr std::size_t kAlignBytes = std::size_t{2} << 20U;  ///< blocks' alignment and size unit

  /// The one cache. It is never destroyed, so that arenas destroyed at exit, after it would
  /// have been (static objects, threads still running), can still give their blocks back.
  static BlockCache& instance() {
    static BlockCache* const cache = new BlockCache();  // NOLINT(cppcoreguidelines-owning-memory)
    return *cache;
  }
  BlockCache(const BlockCache&) = delete;
  BlockCache& operator=(const BlockCache&) = delete;

  /// A block of `bytes` (a multiple of kAlignBytes), kAlignBytes-aligned: a cached one of that
  /// size, else a new one on the pages pages() says. Throws std::bad_alloc.
  void* acquire(std::size_t bytes) {
    ArenaPages pages = ArenaPages::kSmall;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      ++live_blocks_;
      for (std::size_t i = blocks_.size(); i-- > 0;) {
        if (blocks_[i].bytes != bytes) continue;
        void* p = blocks_[i].p;
        blocks_[i] = blocks_.back();
        blocks_.pop_back();
        held_bytes_ -= bytes;
        CTP_ARENA_UNPOISON(p, bytes);
        return p;
      }
      pages = pages_;
    }
    try {
      return new_block(bytes, pages);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex_);
      --live_blocks_;
      throw;
    }
  }
  /// Takes back a block from acquire(): keeps it, freeing the oldest cached ones if it would not
  /// fit under the limit, or gives it back to the system if it is larger than the limit (or the
  /// list cannot grow).
  void release(void* p, std::size_t bytes) noexcept {
    const std::lock_guard<std::mutex> lock(mutex_);
    --live_blocks_;
    if (bytes > limit_bytes_) {
      free_block(Block{p, bytes});
      return;
    }
    std::size_t drop = 0;
    std::size_t held = held_bytes_;
    while (held + bytes > limit_bytes_) held -= blocks_[drop++].bytes;
    for (std::size_t i = 0; i < drop; ++i) free_block(blocks_[i]);
    blocks_.erase(blocks_.begin(), blocks_.begin() + static_cast<std::ptrdiff_t>(drop));
    held_bytes_ = held;
    try {
      blocks_.push_back(Block{p, bytes});
    } catch (...) {  // out of memory for the list itself
      free_block(Block{p, bytes});
      return;
    }
    held_bytes_ += bytes;
    CTP_ARENA_POISON(p, bytes);
  }
  /// Sets the most the cache may hold (0: cache nothing) and frees what is above it.
  void set_limit_bytes(std::size_t bytes) {
    const std::lock_guard<std::mutex> lock(mutex_);
    limit_bytes_ = bytes;
    std::size_t drop = 0;
    while (held_bytes_ > limit_bytes_) held_bytes_ -= blocks_[drop++].bytes;  // the oldest first
    for (std::size_t i = 0; i < drop; ++i) free_block(blocks_[i]);
    blocks_.erase(blocks_.begin(), blocks_.begin() + static_cast<std::ptrdiff_t>(drop));
  }
  /// The pages new blocks get. A change frees the cached blocks (so that every block handed out
  /// afterwards has the new kind) and is allowed only while no block is in use: choose it before
  /// building any solver (the command line's --huge-pages does). Throws std::logic_error if
  /// blocks are in use and `pages` differs from pages().
  void set_pages(ArenaPages pages) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (pages == pages_) return;
    if (live_blocks_ > 0) {
      throw std::logic_error("BlockCache::set_pages: " + std::to_string(live_blocks_) +
                             " arena blocks are in use; choose the pages before building any solver");
    }
    pages_ = pages;
    for (const Block& b : blocks_) free_block(b);
    blocks_.clear();
    held_bytes_ = 0;
  }
  [[nodiscard]] ArenaPages pages() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return pages_;
  }
  [[nodiscard]] std::size_t limit_bytes() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return limit_bytes_;
  }

 private:
  friend class testing::BlockCacheInspector;  // the counters below (testing/arena_inspector.h)

  BlockCache() = default;
  ~BlockCache() = default;
  struct Block {
    void* p;
    std::size_t bytes;
  };
  static void advise(void* p, std::size_t bytes, ArenaPages pages) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE) && defined(MADV_NOHUGEPAGE)
    // Advisory: a failure (no THP in this kernel) only costs speed.
    (void)::madvise(p, bytes, pages == ArenaPages::kHuge ? MADV_HUGEPAGE : MADV_NOHUGEPAGE);
#else
    (void)p, (void)bytes, (void)pages;
#endif
  }
#if defined(__linux__) && !defined(__SANITIZE_ADDRESS__)
  static void* new_block(std::size_t bytes, ArenaPages pages) {
    // Map one alignment unit more than asked, then unmap the ends around the aligned block.
    const std::size_t span = bytes + kAlignBytes;
    void* raw = ::mmap(nullptr, span, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    const auto lo = reinterpret_cast<std::uintptr_t>(raw);
    const std::uintptr_t start = (lo + kAlignBytes - 1) / kAlignBytes * kAlignBytes;
    const std::uintptr_t end = start + bytes;
    if (start > lo) (void)::munmap(raw, start - lo);
    if (lo + span > end) (void)::munmap(reinterpret_cast<void*>(end), lo + span - end);
    void* p = reinterpret_cast<void*>(start);
    advise(p, bytes, pages);
    return p;
  }
  static void free_block(const Block& b) noexcept { (void)::munmap(b.p, b.bytes); }
#else
  static void* new_block(std::size_t bytes, ArenaPages pages) {
    void* p = std::aligned_alloc(kAlignBytes, bytes);
    if (p == nullptr) throw std::bad_alloc();
    advise(p, bytes, pages);
    return p;
  }
  static void free_block(const Block& b) noexcept {
    CTP_ARENA_UNPOISON(b.p, b.bytes);
    std::free(b.p);
  }
#endif
  mutable std::mutex mutex_;
  std::vector<Block> blocks_;
  std::size_t held_bytes_ = 0;
  std::size_t limit_bytes_ = kDefaultLimitBytes;
  std::size_t live_blocks_ = 0;
  ArenaPages pages_ = ArenaPages::kSmall;
};

template <class T>
class ArenaAllocator {
 public:
  using value_type = T;
  static constexpr std::size_t kHugePage = BlockCache::kAlignBytes;

  ArenaAllocator() noexcept = default;
  template <class U>
  ArenaAllocator(const ArenaAllocator<U>& /*other*/) noexcept {}  // NOLINT(google-explicit-constructor)

  T* allocate(std::size_t n) {
    // Rounding up, and the mapping's extra alignment unit, must not overflow.
    if (n > (static_cast<std::size_t>(-1) - 2 * kHugePage) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHugePage) return std::allocator<T>{}.allocate(n);
    return static_cast<T*>(BlockCache::instance().acquire(rounded(bytes)));
  }

  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kHugePage) {
      std::allocator<T>{}.deallocate(p, n);
    } else {
      BlockCache::instance().release(p, rounded(n * sizeof(T)));
    }
  }

  template <class U>
  friend bool operator==(const ArenaAllocator& /*a*/, const ArenaAllocator<U>& /*b*/) noexcept {
    return true;
  }

 private:
  static std::size_t rounded(std::size_t bytes) { return (bytes + kHugePage - 1) / kHugePage * kHugePage; }
};

/// A vector whose storage comes from ArenaAllocator.
template <class T>
using ArenaVector = std::vector<T, ArenaAllocator<T>>;

/// A growable array of a trivially copyable type. Small blocks live on malloc / realloc; from
/// 1 MiB on (Linux) a block is mapped directly and grows by mremap, which moves its pages instead
/// of copying them: growing a 700 MB arena inside a 100 ms search step then takes microseconds
/// instead of a copy of hundreds of milliseconds. (glibc's realloc does this only for blocks above
/// its mmap threshold, which it raises, up to 32 MiB, each time a mapped block is freed, so the
/// solvers' node arenas ended up on the heap and were copied: perf on Tag counted 46 % of the
/// page faults in realloc's copies.) These blocks are not marked for huge pages: measured on Tag
/// at 100 ms per step, huge pages under realloc / mremap gave searches that stalled for up to
/// 900 ms (p99 of the step time 916 ms against 234 ms without). Only the members the solvers use.
template <class T>
class TrivialArena {
  static_assert(std::is_trivially_copyable_v<T>);
  static_assert(alignof(T) <= alignof(std::max_align_t), "malloc / mmap alignment");

 public:
  using value_type = T;
  TrivialArena() noexcept = default;
  TrivialArena(const TrivialArena& o) { assign(o.begin(), o.end()); }
  TrivialArena(TrivialArena&& o) noexcept { swap(o); }
  TrivialArena& operator=(const TrivialArena& o) {
    if (this != &o) assign(o.begin(), o.end());
    return *this;
  }
  TrivialArena& operator=(TrivialArena&& o) noexcept {
    TrivialArena t(std::move(o));
    swap(t);
    return *this;
  }
  ~TrivialArena() { release(); }

  [[nodiscard]] std::size_t size() const noexcept { return n_; }
  [[nodiscard]] std::size_t capacity() const noexcept { return cap_; }
  [[nodiscard]] bool empty() const noexcept { return n_ == 0; }
  T* data() noexcept { return p_; }
  const T* data() const noexcept { return p_; }
  T* begin() noexcept { return p_; }
  T* end() noexcept { return p_ + n_; }
  const T* begin() const noexcept { return p_; }
  const T* end() const noexcept { return p_ + n_; }
  T& operator[](std::size_t i) noexcept { return p_[i]; }
  const T& operator[](std::size_t i) const noexcept { return p_[i]; }
  T& back() noexcept { return p_[n_ - 1]; }
  void pop_back() noexcept { --n_; }

  void push_back(const T& v) {
    if (n_ == cap_) {
      const T copy = v;  // v may live in this arena
      grow(n_ + 1);
      std::memcpy(static_cast<void*>(p_ + n_), &copy, sizeof(T));
    } else {
      std::memcpy(static_cast<void*>(p_ + n_), &v, sizeof(T));
    }
    ++n_;
  }
  void clear() noexcept { n_ = 0; }
  void reserve(std::size_t n) {
    if (n > cap_) reallocate(n);
  }
  void resize(std::size_t n) {
    reserve(n);
    for (std::size_t i = n_; i < n; ++i) new (p_ + i) T();
    n_ = n;
  }
  void assign(std::size_t n, const T& v) {
    n_ = 0;
    reserve(n);
    for (std::size_t i = 0; i < n; ++i) new (p_ + i) T(v);
    n_ = n;
  }
  void assign(const T* first, const T* last) {
    const auto n = static_cast<std::size_t>(last - first);
    n_ = 0;
    reserve(n);
    if (n > 0) std::memcpy(static_cast<void*>(p_), first, n * sizeof(T));
    n_ = n;
  }
  void swap(TrivialArena& o) noexcept {
    std::swap(p_, o.p_);
    std::swap(n_, o.n_);
    std::swap(cap_, o.cap_);
  }
  /// Reduces the capacity to max(size(), cap) (mremap, realloc, or a copy onto the heap when the
  /// block falls below 1 MiB).
  void shrink_to(std::size_t cap) {
    cap = std::max(cap, n_);
    if (cap < cap_ && cap > 0) reallocate(cap);
  }
  void shrink_to_fit() {
    if (n_ == 0) {
      release();
    } else if (cap_ > n_) {
      reallocate(n_);
    }
  }

 private:
  void grow(std::size_t need) { reallocate(std::max<std::size_t>({need, 2 * cap_, 64})); }
  static constexpr std::size_t kMapBytes = std::size_t{1} << 20U;  ///< blocks this large are mapped
  static constexpr std::size_t kPage = 4096;
  static bool mapped(std::size_t bytes) {
#if defined(__linux__) && !defined(__SANITIZE_ADDRESS__)
    return bytes >= kMapBytes;
#else
    (void)bytes;  // elsewhere, and under AddressSanitizer (which checks heap blocks only), realloc
    return false;
#endif
  }
  static std::size_t page_rounded(std::size_t bytes) { return (bytes + kPage - 1) / kPage * kPage; }

  void reallocate(std::size_t cap) {
    if (cap > static_cast<std::size_t>(-1) / sizeof(T) - kPage) throw std::bad_array_new_length();
    const std::size_t old_bytes = cap_ * sizeof(T);
    std::size_t new_bytes = cap * sizeof(T);
    void* q = nullptr;
#if defined(__linux__)
    if (mapped(new_bytes)) {
      new_bytes = page_rounded(new_bytes);
      if (mapped(old_bytes)) {
        q = ::mremap(static_cast<void*>(p_), old_bytes, new_bytes, MREMAP_MAYMOVE);
      } else {
        q = ::mmap(nullptr, new_bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (q != MAP_FAILED) {
#if defined(MADV_NOHUGEPAGE)
          // Not on huge pages even where THP is "always": see the class comment.
          (void)::madvise(q, new_bytes, MADV_NOHUGEPAGE);
#endif
          if (n_ > 0) std::memcpy(q, static_cast<const void*>(p_), n_ * sizeof(T));
          std::free(p_);
        }
      }
      if (q == MAP_FAILED) throw std::bad_alloc();
    } else if (mapped(old_bytes)) {
      q = std::malloc(new_bytes);
      if (q == nullptr) throw std::bad_alloc();
      if (n_ > 0) std::memcpy(q, static_cast<const void*>(p_), n_ * sizeof(T));
      ::munmap(static_cast<void*>(p_), old_bytes);
    } else
#endif
    {
      q = std::realloc(static_cast<void*>(p_), new_bytes);
      if (q == nullptr) throw std::bad_alloc();
    }
    p_ = static_cast<T*>(q);
    cap_ = new_bytes / sizeof(T);
  }
  void release() noexcept {
#if defined(__linux__)
    if (mapped(cap_ * sizeof(T))) {
      ::munmap(static_cast<void*>(p_), cap_ * sizeof(T));
    } else
#endif
    {
      std::free(p_);
    }
    p_ = nullptr;
    cap_ = 0;
  }

  T* p_ = nullptr;
  std::size_t n_ = 0;
  std::size_t cap_ = 0;
};

/// A growable array in fixed chunks of at most 4 MiB (a power-of-two number of elements), each
/// from ArenaAllocator (2 MiB-aligned, pages as ArenaPages says): growing never moves or copies an element, so a search that
/// outgrows its arena does not stall for a copy, and elements keep their addresses. For the
/// largest arena (ABT's history entries). Only the members the solvers use.
///
/// The oldest chunks can be given back while the rest stay where they are (`release_before`):
/// indices keep counting from where they were, and the elements below `front()` must not be
/// touched again. `drop_front()` renumbers the rest from 0 (index i becomes i - front());
/// `clear()` makes the whole index range usable again.
template <class T>
class ChunkedArena {
  static_assert(std::is_trivially_copyable_v<T>);
  static constexpr std::size_t per_chunk_log2() {
    std::size_t k = 0;
    while ((std::size_t{2} << k) * sizeof(T) <= (std::size_t{4} << 20U)) ++k;
    return k;
  }

 public:
  using value_type = T;
  static constexpr std::size_t kShift = per_chunk_log2();
  static constexpr std::size_t kPerChunk = std::size_t{1} << kShift;

  ChunkedArena() noexcept = default;
  ChunkedArena(const ChunkedArena&) = delete;
  ChunkedArena& operator=(const ChunkedArena&) = delete;
  ChunkedArena(ChunkedArena&& o) noexcept { swap(o); }
  ChunkedArena& operator=(ChunkedArena&& o) noexcept {
    ChunkedArena t(std::move(o));
    swap(t);
    return *this;
  }
  ~ChunkedArena() {
    n_ = 0;
    shrink_to(0);  // with no element kept, every chunk is freed
  }

  [[nodiscard]] std::size_t size() const noexcept { return n_; }
  /// The index range the chunks cover, released ones included (growth starts past it).
  [[nodiscard]] std::size_t capacity() const noexcept { return chunks_.size() * kPerChunk; }
  /// Elements the held chunks have room for (what the arena holds in memory).
  [[nodiscard]] std::size_t held_capacity() const noexcept { return (chunks_.size() - released_) * kPerChunk; }
  /// The first index still backed by memory (0 unless chunks were released).
  [[nodiscard]] std::size_t front() const noexcept { return released_ * kPerChunk; }
  [[nodiscard]] bool empty() const noexcept { return n_ == 0; }
  T& operator[](std::size_t i) noexcept { return chunks_[i >> kShift][i & (kPerChunk - 1)]; }
  const T& operator[](std::size_t i) const noexcept { return chunks_[i >> kShift][i & (kPerChunk - 1)]; }

  void push_back(const T& v) {
    if (n_ == capacity()) add_chunk();  // existing elements do not move: v stays valid
    std::memcpy(static_cast<void*>(&(*this)[n_]), &v, sizeof(T));
    ++n_;
  }
  /// Drops every element; released chunks' slots are closed up, so index 0 is usable again.
  void clear() noexcept {
    n_ = 0;
    if (released_ > 0) {
      chunks_.erase(chunks_.begin(), chunks_.begin() + static_cast<std::ptrdiff_t>(released_));
      released_ = 0;
    }
  }
  void reserve(std::size_t n) {
    while (capacity() < n) add_chunk();
  }
  /// Gives back every chunk whose elements all lie below `index` (at most size()); the elements
  /// from front() on stay where they are.
  void release_before(std::size_t index) noexcept {
    index = std::min(index, n_);
    ArenaAllocator<T> alloc;
    while (released_ < chunks_.size() && (released_ + 1) * kPerChunk <= index) {
      alloc.deallocate(chunks_[released_], kPerChunk);
      chunks_[released_] = nullptr;
      ++released_;
    }
  }
  /// Closes up the released range: element i is then at index i - front() (as it was before the
  /// call), and front() is 0. Allocates nothing.
  void drop_front() noexcept {
    n_ -= front();
    chunks_.erase(chunks_.begin(), chunks_.begin() + static_cast<std::ptrdiff_t>(released_));
    released_ = 0;
  }
  /// Shrinking only drops elements (not below front()); growing value-initialises the new ones.
  void resize(std::size_t n) {
    if (n < front()) throw std::logic_error("ChunkedArena::resize below the released range");
    reserve(n);
    for (std::size_t i = n_; i < n; ++i) new (&(*this)[i]) T();
    n_ = n;
  }
  void swap(ChunkedArena& o) noexcept {
    chunks_.swap(o.chunks_);
    std::swap(n_, o.n_);
    std::swap(released_, o.released_);
  }
  /// Frees the chunks beyond max(size(), cap) elements.
  void shrink_to(std::size_t cap) {
    cap = std::max(cap, n_);
    const std::size_t keep = std::max((cap + kPerChunk - 1) >> kShift, released_);
    ArenaAllocator<T> alloc;
    while (chunks_.size() > keep) {
      alloc.deallocate(chunks_.back(), kPerChunk);
      chunks_.pop_back();
    }
    if (n_ == 0 && cap == 0) clear();  // the released slots too: nothing is left
  }

 private:
  void add_chunk() {
    chunks_.reserve(chunks_.size() + 1);
    chunks_.push_back(ArenaAllocator<T>{}.allocate(kPerChunk));
  }

  std::vector<T*> chunks_;  ///< nullptr for the released_ first ones
  std::size_t n_ = 0;
  std::size_t released_ = 0;
};

/// The solvers' arena type: TrivialArena for trivially copyable element types, else ArenaVector.
template <class T>
using Arena = std::conditional_t<std::is_trivially_copyable_v<T>, TrivialArena<T>, ArenaVector<T>>;

}  // namespace ctp::pomdp
