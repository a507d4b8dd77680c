#include "ctp/io/params_yaml.h"

namespace ctp::io {

const YamlValue* FieldLocations::find(std::string field) const {
  while (!field.empty()) {
    if (const auto it = at_.find(field); it != at_.end()) return &it->second;
    const std::size_t cut = field.find_last_of(".[");
    if (cut == std::string::npos) break;
    field.resize(cut);
  }
  return nullptr;
}

void FieldLocations::fail(const FieldError& e, const YamlValue& fallback) const {
  const YamlValue* v = find(e.field());
  throw InvalidInputError((v != nullptr ? v->location() : fallback.location()) + ": " + e.what());
}

}  // namespace ctp::io
