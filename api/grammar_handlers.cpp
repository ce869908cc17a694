#include "api/grammar_handlers.hpp"

#include <algorithm>
#include <cmath>

#include "api/grammar_json.hpp"
#include "api/json_body.hpp"
#include "api/json_text.hpp"
#include "api/problem.hpp"
#include "engine/derivation/sampler.hpp"
#include "engine/evaluation/compatibility.hpp"
#include "engine/grammar/attribute_program.hpp"
#include "engine/grammar/parser.hpp"
#include "engine/grammar/validation.hpp"

namespace mpseq::api {
namespace {

using nlohmann::json;

// Parse and sample answers carry derivation trees as deep as the sentence is long.
std::string dump(const json& j) {
  return json_text(j);
}

json log_or_null(double log_p) {
  return std::isfinite(log_p) ? json(log_p) : json(nullptr);
}

Response unprocessable(const std::string& detail, const std::vector<Problem>& problems,
                       const Request* request) {
  return problem(422, "Unprocessable Content", detail, problems,
                 request ? request->request_id : std::string());
}

// The body as an object; an empty body is {} for operations whose members are all optional.
Expected<json> body_object(const Request& request, bool empty_allowed) {
  if (request.body.empty() && empty_allowed) return json::object();
  auto j = parse_json_body(request.body);
  if (!j) return j.take_error();
  if (!j->is_object()) return Error::at("", "the body must be a JSON object");
  return j;
}

// An unsigned integer member, or a problem at its pointer; its range is the engine's to check.
void read_count(const json& body, const char* key, std::uint64_t& out, std::vector<Problem>& problems) {
  if (!body.contains(key)) return;
  const json& v = body[key];
  const std::string at = std::string("/") + key;
  if (!v.is_number_integer()) {
    problems.push_back({at, "must be an integer"});
  } else if (v.is_number_unsigned()) {
    out = v.get<std::uint64_t>();
  } else if (const auto s = v.get<std::int64_t>(); s < 0) {
    problems.push_back({at, "must not be negative"});
  } else {
    out = static_cast<std::uint64_t>(s);
  }
}

void reject_unknown(const json& body, std::initializer_list<const char*> known,
                    std::vector<Problem>& problems) {
  for (const auto& [key, value] : body.items()) {
    (void)value;
    bool ok = false;
    for (const char* k : known) ok = ok || key == k;
    if (!ok) problems.push_back({pointer_append("", key), "unknown member"});
  }
}

// The problems in the order of the members they are about, unknown members first: the same list
// whichever layer found each.
void order_by_member(std::vector<Problem>& problems, std::initializer_list<const char*> members) {
  const auto rank = [&](const Problem& p) {
    std::size_t r = 0;
    for (const char* m : members) {
      ++r;
      if (p.where == pointer_append("", m)) return r;
    }
    return std::size_t{0};
  };
  std::stable_sort(problems.begin(), problems.end(),
                   [&](const Problem& a, const Problem& b) { return rank(a) < rank(b); });
}

}  // namespace

Response handle_validate(std::string_view grammar_document, const primitives::Library* library) {
  GrammarFormat format = GrammarFormat::automatic;
  auto spec = read_grammar_spec(grammar_document, GrammarFormat::automatic, &format);
  if (!spec) return problem(spec.error());
  // One pass of validation for both lists; the spec moves into the grammar, which keeps it.
  std::vector<Problem> problems;
  bool blocking = false;
  for (auto& finding : grammar::find_problems(*spec)) {
    blocking = blocking || finding.severity == grammar::Severity::blocking;
    problems.push_back(std::move(finding.problem));
  }
  std::optional<grammar::Grammar> built;
  if (!blocking) {
    auto g = grammar::Grammar::build(std::move(*spec));
    if (g) built.emplace(std::move(*g));
  }
  if (library && built) {
    auto incompatible = evaluation::check_compatibility(*built, *library);
    problems.insert(problems.end(), incompatible.begin(), incompatible.end());
  }
  if (!problems.empty()) {
    return unprocessable(grammar::problems_summary(problems), problems, nullptr);
  }
  const grammar::GrammarSpec& valid = built->spec();
  json out = {{"valid", true},
              {"format", to_string(format)},
              {"name", built->name()},
              {"start", grammar::effective_start(valid)},
              {"counts",
               {{"rules", built->rules().size()},
                {"nonterminals", built->nonterminals().size()},
                {"terminals", built->terminals().size()}}},
              {"grammar", grammar_to_json(valid)},
              {"text", grammar_to_text(valid)}};
  if (library) out["library"] = library->name;
  return json_response(200, dump(out));
}

Response handle_parse(const grammar::Grammar& grammar, const Request& request) {
  auto body = body_object(request, false);
  if (!body) return problem(body.error(), request.request_id);
  std::vector<Problem> problems;
  reject_unknown(*body, {"sequence"}, problems);
  std::vector<std::string> names;
  if (!body->contains("sequence")) {
    problems.push_back({"/sequence", "is required: the terminals to parse, as an array of names"});
  } else if (!(*body)["sequence"].is_array()) {
    problems.push_back({"/sequence", "must be an array of terminal names"});
  } else {
    const json& seq = (*body)["sequence"];
    // Before the elements, so an overlong body is one problem, not one per element.
    if (auto length = grammar::check_sequence_length(seq.size()); !length)
      return problem(length.error(), request.request_id);
    for (std::size_t i = 0; i < seq.size(); ++i) {
      if (!seq[i].is_string())
        problems.push_back({pointer_append("/sequence", i), "must be a string"});
      else
        names.push_back(seq[i].get<std::string>());
    }
  }
  if (!problems.empty()) return unprocessable("invalid parse request", problems, &request);
  auto sequence = grammar::to_sequence(grammar, names);
  if (!sequence) return problem(sequence.error(), request.request_id);
  auto result = grammar::parse(grammar, *sequence);
  if (!result) return problem(result.error(), request.request_id);
  json out = {{"probability", result->probability},
              {"log_probability", log_or_null(result->log_probability)}};
  if (result->best) {
    // User attributes (docs/attributes.md): the most probable context-free parse, checked against
    // the conditions, its tree with the values.
    grammar::AttributeProgram::Verdict conditions;
    if (const auto* program = grammar.attributes())
      conditions = program->evaluate(grammar, result->best->tree);
    out["best"] = {{"probability", result->best->probability},
                   {"log_probability", result->best->log_probability},
                   {"tree", derivation_to_json(grammar, result->best->tree)}};
    if (grammar.attributes()) {
      out["best"]["conditions"] = {{"hold", conditions.ok}};
      if (!conditions.ok) out["best"]["conditions"]["reason"] = conditions.reason;
    }
  } else {
    out["best"] = nullptr;
  }
  return json_response(200, dump(out));
}

Response handle_sample(const grammar::Grammar& grammar, const Request& request) {
  auto body = body_object(request, true);
  if (!body) return problem(body.error(), request.request_id);
  std::vector<Problem> problems;
  reject_unknown(*body, {"n", "seed", "max_depth"}, problems);
  derivation::SampleOptions options;
  std::uint64_t n = 1, seed = 0, max_depth = options.max_depth;
  read_count(*body, "n", n, problems);
  read_count(*body, "seed", seed, problems);
  read_count(*body, "max_depth", max_depth, problems);
  options.max_depth = max_depth;
  for (auto& p : derivation::check_sample(n, options)) problems.push_back(std::move(p));
  if (!problems.empty()) {
    order_by_member(problems, {"n", "seed", "max_depth"});
    return unprocessable("invalid sample request", problems, &request);
  }
  auto samples = derivation::sample(grammar, n, seed, options);
  if (!samples) return problem(samples.error(), request.request_id);
  json list = json::array();
  for (const auto& s : *samples) {
    json terminals = json::array();
    for (auto t : s.terminals) terminals.push_back(grammar.symbol_name(t));
    list.push_back({{"terminals", std::move(terminals)},
                    {"probability", s.probability},
                    {"log_probability", s.log_probability},
                    {"tree", derivation_to_json(grammar, s.tree)}});
  }
  return json_response(200, dump({{"seed", seed}, {"samples", std::move(list)}}));
}

}  // namespace mpseq::api
