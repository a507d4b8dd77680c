#pragma once
/// Allocator of the solvers' large arenas (history entries, nodes, statistics).
///
/// A search writes hundreds of megabytes of fresh arena per episode; with 4 KiB pages every first
/// touch is a page fault, and on a virtual machine those faults took a quarter of ABT's time on
/// Tag (measured with perf, docs/solvers.md). Blocks of at least 2 MiB are therefore allocated
/// 2 MiB-aligned and, on Linux, marked for transparent huge pages (madvise(MADV_HUGEPAGE), which
/// works when the system's THP mode is "madvise" or "always"): 512 times fewer faults. Smaller
/// blocks come from std::allocator. Stateless; all instances are interchangeable.

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace ctp::pomdp {

template <class T>
class ArenaAllocator {
 public:
  using value_type = T;
  static constexpr std::size_t kHugePage = std::size_t{2} << 20U;

  ArenaAllocator() noexcept = default;
  template <class U>
  ArenaAllocator(const ArenaAllocator<U>& /*other*/) noexcept {}  // NOLINT(google-explicit-constructor)

  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHugePage) return std::allocator<T>{}.allocate(n);
    void* p = std::aligned_alloc(kHugePage, rounded(bytes));
    if (p == nullptr) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    (void)::madvise(p, rounded(bytes), MADV_HUGEPAGE);  // advisory: failure only costs speed
#endif
    return static_cast<T*>(p);
  }

  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kHugePage) {
      std::allocator<T>{}.deallocate(p, n);
    } else {
      std::free(p);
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

}  // namespace ctp::pomdp
