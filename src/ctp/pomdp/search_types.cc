#include "ctp/pomdp/search_types.h"

#include <cmath>
#include <string>

#include "ctp/common/error.h"

namespace ctp::pomdp {

void Budget::check_relations(const std::string& where) const {
  if (iterations == 0 && time_ms == 0.0) {
    throw FieldError(where, "set iterations > 0 or time_ms > 0 (both are zero, the search would never end)");
  }
}

void AbtParams::check_relations(const std::string& where) const {
  if (max_root_histories != 0 && max_root_histories < min_particles) {
    throw FieldError(where + ".max_root_histories", std::to_string(max_root_histories),
                     "expected 0 (no bound) or >= min_particles (" + std::to_string(min_particles) + ")");
  }
}

double checked_discount(double discount) {
  if (!(discount > 0.0 && discount <= 1.0)) {
    throw InvalidInputError("model.discount() must be in (0, 1], got " + std::to_string(discount));
  }
  return discount;
}

void fill_storage_stats(SearchStats& st, std::uint64_t iterations, std::uint64_t tree_nodes,
                        std::uint64_t history_steps, std::uint64_t memory_bytes) {
  st.iterations = iterations;
  st.tree_nodes = tree_nodes;
  st.history_steps = history_steps;
  st.memory_bytes = memory_bytes;
  st.bytes_per_history_step =
      history_steps == 0 ? 0.0 : static_cast<double>(memory_bytes) / static_cast<double>(history_steps);
}

}  // namespace ctp::pomdp
