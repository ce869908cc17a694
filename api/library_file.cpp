#include "api/library_file.hpp"

#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "api/library_json.hpp"

namespace mpseq::api {
namespace {

using nlohmann::json;

bool same(const json& a, const json& b, const std::string& where, std::string& diff) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    if (std::abs(x - y) <= 1e-12 + 1e-9 * std::max(std::abs(x), std::abs(y))) return true;
    diff = where + ": " + a.dump() + " != " + b.dump();
    return false;
  }
  if (a.type() != b.type() || a.size() != b.size()) {
    diff = where + ": different shape";
    return false;
  }
  if (a.is_object()) {
    for (const auto& [k, v] : a.items()) {
      if (!b.contains(k)) {
        diff = where + "/" + k + ": missing";
        return false;
      }
      if (!same(v, b[k], where + "/" + k, diff)) return false;
    }
    return true;
  }
  if (a.is_array()) {
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!same(a[i], b[i], where + "/" + std::to_string(i), diff)) return false;
    return true;
  }
  if (a != b) diff = where + ": " + a.dump() + " != " + b.dump();
  return a == b;
}

}  // namespace

std::string library_file_text(const primitives::Library& library) {
  const json j = library_to_json(library);
  std::ostringstream s;
  s << "{\n  \"name\": " << j["name"].dump() << ",\n  \"dims\": " << j["dims"].dump()
    << ",\n  \"primitives\": {";
  bool first = true;
  for (const auto& [name, p] : j["primitives"].items()) {
    s << (first ? "\n" : ",\n") << "    " << json(name).dump() << ": " << p.dump();
    first = false;
  }
  s << "\n  }";
  for (const auto& [key, value] : j.items())
    if (key != "name" && key != "dims" && key != "primitives")
      s << ",\n  " << json(key).dump() << ": " << value.dump();
  s << "\n}\n";
  return s.str();
}

Expected<std::optional<std::string>> library_file_difference(std::string_view text,
                                                             const primitives::Library& library) {
  const json file = json::parse(text, nullptr, false);
  if (file.is_discarded()) return Error{ErrorCode::malformed, "is not JSON", {}};
  std::string diff;
  if (same(file, library_to_json(library), "", diff)) return std::optional<std::string>();
  return std::optional<std::string>(diff);
}

}  // namespace mpseq::api
