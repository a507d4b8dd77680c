#include "ctp/problems/tiger.h"

#include <cmath>
#include <string>

#include "ctp/common/error.h"

namespace ctp::problems {

void Tiger::Params::validate() const {
  if (!(listen_accuracy >= 0.5 && listen_accuracy <= 1.0))
    throw InvalidInputError("tiger.listen_accuracy must be in [0.5, 1], got " + std::to_string(listen_accuracy));
  if (!(discount > 0.0 && discount <= 1.0))
    throw InvalidInputError("tiger.discount must be in (0, 1], got " + std::to_string(discount));
  if (!std::isfinite(listen_reward) || !std::isfinite(open_tiger_reward) || !std::isfinite(open_free_reward))
    throw InvalidInputError("tiger rewards must be finite");
}

Tiger::Tiger(Params p) : p_(p) { p_.validate(); }

}  // namespace ctp::problems
