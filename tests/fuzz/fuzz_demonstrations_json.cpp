// Demonstrations (POST /v1/libraries/learn, `mpseq learn`): the JSON decoder and learning itself on
// arbitrary bodies. The first byte picks the query (type promp/dmp, basis size) so both learners run.
// Properties: never a 5xx, the body is JSON, and an accepted one is a primitive that decodes as
// a library entry.
#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "api/library_json.hpp"
#include "api/primitive_handlers.hpp"
#include "fuzz_support.hpp"

using namespace mpseq;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  api::Request request;
  const std::uint8_t selector = data[0];
  if (selector & 1) request.query["type"] = (selector & 2) ? "dmp" : "promp";
  if (selector & 4) request.query["n"] = std::to_string(1 + (selector >> 3));
  request.body.assign(reinterpret_cast<const char*>(data) + 1, size - 1);
  const auto response = api::handle_learn(request);
  MPSEQ_FUZZ_CHECK(response.status < 500, "learn answered a 5xx to a client's body");
  const auto body = nlohmann::json::parse(response.body, nullptr, false);
  MPSEQ_FUZZ_CHECK(!body.is_discarded(), "learn answered a body that is not JSON");
  if (response.status >= 300) return 0;
  const std::vector<std::string> dims = [&] {
    std::vector<std::string> out;
    const auto in = nlohmann::json::parse(request.body, nullptr, false);
    if (in.is_object() && in.contains("dims") && in["dims"].is_array())
      for (const auto& d : in["dims"])
        if (d.is_string()) out.push_back(d.get<std::string>());
    return out;
  }();
  auto primitive = api::primitive_from_json(body, dims, "");
  MPSEQ_FUZZ_CHECK(primitive.has_value(), "a learned primitive does not decode as a library entry");
  return 0;
}
