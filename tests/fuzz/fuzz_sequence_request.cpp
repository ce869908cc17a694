// The sequence request decoder and handler (api/sequence_handler.hpp, POST /v1/sequences and
// `mpseq sequence`) on arbitrary bodies, with the small grammar and library of fuzz_support in the
// catalog under the name "small" (bodies may also carry either inline). Budgets in the body are
// clamped (deadline 100 ms, 20 000 evaluations, 8 draws, 20 trajectory samples) so one input stays
// fast; everything else reaches the handler as the fuzzer wrote it. Properties: never a 5xx, the
// body is JSON, and a 2xx answer has a status and sequences.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "api/grammar_json.hpp"
#include "api/handler.hpp"
#include "api/json_body.hpp"
#include "api/problem.hpp"
#include "api/sequence_handler.hpp"
#include "fuzz_support.hpp"

using namespace mpseq;
using nlohmann::json;

namespace {

class SmallCatalog final : public api::Catalog {
 public:
  SmallCatalog() {
    auto loaded = api::load_grammar(fuzz::small_grammar_text());
    MPSEQ_FUZZ_CHECK(loaded.has_value(), "the fixture grammar is refused");
    grammar_ = *loaded;
  }
  Expected<std::shared_ptr<const grammar::Grammar>> grammar(std::string_view id_or_name) const override {
    return id_or_name == "small" ? grammar_ : nullptr;
  }
  Expected<std::shared_ptr<const primitives::Library>> library(std::string_view id_or_name) const override {
    return id_or_name == "small" ? fuzz::small_library() : nullptr;
  }

 private:
  std::shared_ptr<const grammar::Grammar> grammar_;
};

// As the transports answer a body: read (its resources resolved through the catalog), then answered.
api::Response answer(const api::Request& request, const api::Context& context) {
  auto body = api::parse_json_body(request.body);
  if (!body) return api::problem(body.error(), request.request_id);
  return api::answer_sequence_body(*body, context, request.request_id);
}

void clamp(json& object, const char* key, double most) {
  if (object.is_object() && object.contains(key) && object[key].is_number() && object[key].get<double>() > most)
    object[key] = most;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const SmallCatalog catalog;
  api::Request request;
  request.body.assign(reinterpret_cast<const char*>(data), size);
  auto body = json::parse(request.body, nullptr, false);
  if (body.is_object()) {
    clamp(body, "n", 8);
    clamp(body, "k", 8);
    if (body.contains("options") && body["options"].is_object()) {
      auto& options = body["options"];
      clamp(options, "deadline_ms", 100);
      clamp(options, "max_evaluations", 20000);
      clamp(options, "trajectory_samples", 20);
      clamp(options, "max_depth", 64);
    } else if (!body.contains("options")) {
      body["options"] = {{"deadline_ms", 100}, {"max_evaluations", 20000}};
    }
    request.body = body.dump(-1, ' ', false, json::error_handler_t::replace);
  }
  api::Context context;
  context.catalog = &catalog;
  const auto response = answer(request, context);
  MPSEQ_FUZZ_CHECK(response.status < 500, "a 5xx for a client's request");
  const auto answer = json::parse(response.body, nullptr, false);
  MPSEQ_FUZZ_CHECK(!answer.is_discarded(), "an answer that is not JSON");
  if (response.status >= 200 && response.status < 300) {
    MPSEQ_FUZZ_CHECK(answer.contains("status") && answer["status"].is_string(), "a result without a status");
    MPSEQ_FUZZ_CHECK(answer.contains("sequences") && answer["sequences"].is_array(), "a result without sequences");
  }
  return 0;
}
