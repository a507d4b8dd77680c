#pragma once
/// Test-only access to the counters of the arenas' BlockCache (arena_allocator.h). For tests
/// only: not part of the library's interface.

#include <cstddef>
#include <mutex>

#include "ctp/pomdp/arena_allocator.h"

namespace ctp::pomdp::testing {

class BlockCacheInspector {
 public:
  /// `cache` must outlive the inspector.
  explicit BlockCacheInspector(const BlockCache& cache) : cache_(&cache) {}

  /// Bytes held in the cache now (allocated from the system, not in use by any arena).
  [[nodiscard]] std::size_t held_bytes() const {
    const std::lock_guard<std::mutex> lock(cache_->mutex_);
    return cache_->held_bytes_;
  }
  /// Blocks handed out by acquire() and not yet released.
  [[nodiscard]] std::size_t live_blocks() const {
    const std::lock_guard<std::mutex> lock(cache_->mutex_);
    return cache_->live_blocks_;
  }

 private:
  const BlockCache* cache_;
};

/// An inspector of `cache`.
[[nodiscard]] inline BlockCacheInspector inspect(const BlockCache& cache) { return BlockCacheInspector(cache); }

}  // namespace ctp::pomdp::testing
