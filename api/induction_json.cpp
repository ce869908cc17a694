#include "api/induction_json.hpp"

#include <set>
#include <type_traits>

#include "api/json_body.hpp"
#include "api/library_json.hpp"
#include "engine/grammar/names.hpp"
#include "engine/induction/induce.hpp"
#include "engine/induction/limits.hpp"

namespace mpseq::api {

namespace {

using nlohmann::json;

struct Problems {
  std::vector<Problem> list;
  void add(std::string where, std::string message) {
    if (list.size() < 200) list.push_back({std::move(where), std::move(message)});
  }
  void add_all(const Error& error) {
    for (const auto& p : error.problems) add(p.where, p.message);
  }
  Error error(ErrorCode code = ErrorCode::invalid_input) const {
    std::string message = list.front().where + ": " + list.front().message;
    if (list.size() > 1) message += " (and " + std::to_string(list.size() - 1) + " more problems)";
    return Error{code, std::move(message), list};
  }
};

void read_terminal_list(const json& j, const std::string& where, std::vector<std::string>& out,
                        Problems& problems) {
  if (!j.is_array()) {
    problems.add(where, "must be an array of terminal names");
    return;
  }
  // Before the terminals, so an overlong demonstration is one problem, not one per terminal.
  if (auto length = induction::check_demonstration_length(j.size(), where); !length)
    return problems.add_all(length.error());
  for (std::size_t k = 0; k < j.size(); ++k) {
    if (!j[k].is_string()) {
      problems.add(pointer_append(where, k), "must be a terminal name (a string)");
      continue;
    }
    const auto& name = j[k].get_ref<const std::string&>();
    if (auto defect = grammar::name_defect(name); !defect.empty())
      problems.add(pointer_append(where, k), "terminal " + std::string(defect));
    else
      out.push_back(name);
  }
}

void read_sequences(const json& body, induction::SequenceCorpus& corpus, Problems& problems) {
  const auto it = body.find("sequences");
  if (it == body.end() || !it->is_array()) {
    problems.add("/sequences", "is required: an array of demonstrations, each an array of terminal names");
    return;
  }
  if (auto count = induction::check_demonstration_count(it->size(), "/sequences"); !count)
    return problems.add_all(count.error());
  for (std::size_t k = 0; k < it->size(); ++k) {
    const auto& entry = (*it)[k];
    const auto where = pointer_append("/sequences", k);
    induction::DemonstratedSequence sequence;
    sequence.where = where;
    if (entry.is_array()) {
      read_terminal_list(entry, where, sequence.terminals, problems);
    } else if (entry.is_object()) {
      for (const auto& [key, value] : entry.items())
        if (key != "sequence" && key != "count")
          problems.add(pointer_append(where, key), "unknown member; known: sequence, count");
      if (!entry.contains("sequence"))
        problems.add(where + "/sequence", "is required");
      else
        read_terminal_list(entry["sequence"], where + "/sequence", sequence.terminals, problems);
      if (entry.contains("count")) {
        const auto& c = entry["count"];
        // A negative or fractional count is as wrong as 0: the engine's sentence for all of them.
        const std::uint64_t count =
            c.is_number_unsigned() || (c.is_number_integer() && c.get<long long>() > 0)
                ? c.get<std::uint64_t>()
                : 0;
        if (auto defect = induction::count_defect(count); !defect.empty())
          problems.add(where + "/count", std::move(defect));
        else
          sequence.count = count;
      }
    } else {
      problems.add(where, "must be an array of terminal names or {\"sequence\": [...], \"count\": N}");
      continue;
    }
    if (sequence.terminals.empty() && entry.is_array() && entry.empty())
      problems.add(where, "an empty demonstration: give at least one terminal");
    corpus.sequences.push_back(std::move(sequence));
  }
}

void read_terminals(const json& body, induction::SequenceCorpus& corpus, Problems& problems) {
  const auto it = body.find("terminals");
  if (it == body.end()) return;
  if (!it->is_object()) {
    problems.add("/terminals", "must be an object from terminal name to {\"primitive\"?, \"keywords\"?}");
    return;
  }
  for (const auto& [name, value] : it->items()) {
    const auto where = pointer_append("/terminals", name);
    if (auto defect = grammar::name_defect(name); !defect.empty()) {
      problems.add(where, "terminal " + std::string(defect));
      continue;
    }
    if (!value.is_object()) {
      problems.add(where, "must be an object {\"primitive\"?, \"keywords\"?}");
      continue;
    }
    grammar::TerminalAttributes attributes;
    attributes.primitive = name;  // as in the notation: a terminal runs the primitive of its own name
    for (const auto& [key, v] : value.items()) {
      if (key == "primitive") {
        if (!v.is_string() || !grammar::name_defect(v.get<std::string>()).empty())
          problems.add(where + "/primitive", "must be a primitive's name");
        else
          attributes.primitive = v.get<std::string>();
      } else if (key == "keywords") {
        if (!v.is_array()) {
          problems.add(where + "/keywords", "must be an array of keyword names");
          continue;
        }
        for (std::size_t k = 0; k < v.size(); ++k) {
          if (!v[k].is_string() || !grammar::name_defect(v[k].get<std::string>()).empty())
            problems.add(pointer_append(where + "/keywords", k), "must be a keyword name");
          else
            attributes.keywords.push_back(v[k].get<std::string>());
        }
      } else {
        problems.add(pointer_append(where, key), "unknown member; known: primitive, keywords");
      }
    }
    corpus.terminals[name] = std::move(attributes);
    corpus.terminal_where[name] = where;
  }
}

// An option: a number (an integer >= 0 when `integer`); induction::check_options says which are allowed.
template <class T>
void read_number(const json& options, const char* key, T& into, bool integer, Problems& problems) {
  const auto it = options.find(key);
  if (it == options.end()) return;
  const std::string where = std::string("/options/") + key;
  if (integer ? !(it->is_number_unsigned() || (it->is_number_integer() && it->get<long long>() >= 0))
              : !it->is_number()) {
    problems.add(where, integer ? "must be an integer >= 0" : "must be a number");
    return;
  }
  if constexpr (std::is_integral_v<T>)
    into = integer ? static_cast<T>(it->get<std::uint64_t>()) : static_cast<T>(it->get<double>());
  else
    into = static_cast<T>(it->get<double>());
}

void read_options(const json& body, InductionRequest& request, Problems& problems) {
  const auto it = body.find("options");
  if (it == body.end()) return;
  if (!it->is_object()) {
    problems.add("/options", "must be an object");
    return;
  }
  static const std::set<std::string> known = {
      "search",           "beam_width",        "expansions",    "patience",
      "mcmc_steps",       "mcmc_patience",     "temperature",   "max_proposals",
      "max_chunk_length", "likelihood_weight", "prior_weight",  "dirichlet_weight",
      "dirichlet_alpha",  "poisson_mean",      "em_iterations", "k_sigma"};
  for (const auto& [key, value] : it->items())
    if (!known.count(key)) problems.add(pointer_append("/options", key), "unknown option");
  auto& o = request.options;
  if (it->contains("search")) {
    const auto& s = (*it)["search"];
    const std::string v = s.is_string() ? s.get<std::string>() : "";
    if (v == "beam")
      o.search = induction::SearchKind::beam;
    else if (v == "mcmc")
      o.search = induction::SearchKind::mcmc;
    else if (v == "beam_then_mcmc")
      o.search = induction::SearchKind::beam_then_mcmc;
    else
      problems.add("/options/search", "must be \"beam\", \"mcmc\" or \"beam_then_mcmc\"");
  }
  read_number(*it, "beam_width", o.beam_width, true, problems);
  read_number(*it, "expansions", o.expansions, true, problems);
  read_number(*it, "patience", o.patience, true, problems);
  read_number(*it, "mcmc_steps", o.mcmc_steps, true, problems);
  read_number(*it, "mcmc_patience", o.mcmc_patience, true, problems);
  read_number(*it, "temperature", o.temperature, false, problems);
  read_number(*it, "max_proposals", o.max_proposals, true, problems);
  read_number(*it, "max_chunk_length", o.max_chunk_length, true, problems);
  read_number(*it, "likelihood_weight", o.score.likelihood_weight, false, problems);
  read_number(*it, "prior_weight", o.score.prior_weight, false, problems);
  read_number(*it, "dirichlet_weight", o.score.dirichlet_weight, false, problems);
  read_number(*it, "dirichlet_alpha", o.score.dirichlet_alpha, false, problems);
  read_number(*it, "poisson_mean", o.score.poisson_mean, false, problems);
  read_number(*it, "em_iterations", o.score.em_iterations, true, problems);
  // The reach test's k_sigma is the connectibility's, not the search's: check_options does not see it.
  const double k_sigma = request.reach.k_sigma;
  read_number(*it, "k_sigma", request.reach.k_sigma, false, problems);
  if (!(request.reach.k_sigma >= induction::limits::kMinPositive &&
        request.reach.k_sigma <= induction::limits::kMaxWeight)) {
    problems.add("/options/k_sigma", "must be between " + json(induction::limits::kMinPositive).dump() +
                                         " and " + json(induction::limits::kMaxWeight).dump());
    request.reach.k_sigma = k_sigma;
  }
}

}  // namespace

Expected<induction::SequenceCorpus> read_sequences_document(std::string_view document) {
  const auto first = document.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos || document[first] != '{')
    return induction::parse_sequences_text(document);
  auto body = parse_json_body(document);
  if (!body) return body.take_error();
  if (!body->is_object()) return Error::at("", "must be an object {\"sequences\": [...]}");
  induction::SequenceCorpus corpus;
  Problems problems;
  read_sequences(*body, corpus, problems);
  read_terminals(*body, corpus, problems);
  if (!problems.list.empty()) return problems.error();
  if (auto ok = induction::check_corpus(corpus); !ok) return ok.error();
  return corpus;
}

Expected<InductionRequest> induction_request_from_json(const json& body, const Context& context) {
  if (!body.is_object()) return Error::at("", "the body must be an object {\"sequences\": [...]}");
  InductionRequest request;
  Problems problems;
  static const std::set<std::string> known = {"sequences", "terminals", "library", "seed",
                                              "name",      "options",   "store",   "wait"};
  for (const auto& [key, value] : body.items())
    if (!known.count(key)) problems.add(pointer_append("", key), "unknown member");
  read_sequences(body, request.corpus, problems);
  read_terminals(body, request.corpus, problems);
  read_options(body, request, problems);
  if (auto ok = induction::check_options(request.options); !ok)
    for (const auto& p : ok.error().problems) problems.add(p.where, p.message);
  if (body.contains("seed")) {
    const auto& s = body["seed"];
    if (!s.is_number_unsigned())
      problems.add("/seed", "must be an integer from 0 to 2^64 - 1");
    else
      request.options.seed = s.get<std::uint64_t>();
  }
  if (body.contains("name")) {
    const auto& n = body["name"];
    if (!n.is_string() || !grammar::name_defect(n.get<std::string>()).empty())
      problems.add("/name", "must be a name (letters, digits, _ . -)");
    else
      request.options.name = n.get<std::string>();
  }
  for (const char* flag : {"store", "wait"})
    if (body.contains(flag) && !body[flag].is_boolean())
      problems.add(std::string("/") + flag, "must be true or false");
  request.store = body.contains("store") && body["store"].is_boolean() && body["store"].get<bool>();
  request.wait = !(body.contains("wait") && body["wait"].is_boolean() && !body["wait"].get<bool>());
  if (body.contains("library")) {
    const auto& l = body["library"];
    if (l.is_string()) {
      if (context.catalog) {
        auto stored = context.catalog->library(l.get<std::string>());
        if (!stored) return stored.take_error();  // the store cannot say now: 503, not a final 422
        request.library = std::move(stored).value();
      }
      if (!request.library)
        problems.add("/library", "no stored library has the id or name '" + l.get<std::string>() + "'");
    } else if (l.is_object()) {
      auto loaded = library_from_json(l);
      if (!loaded) {
        for (const auto& p : loaded.error().problems) problems.add("/library" + p.where, p.message);
        if (loaded.error().problems.empty()) problems.add("/library", loaded.error().message);
      } else {
        request.library = std::move(loaded).value();
      }
    } else {
      problems.add("/library", "must be a stored library's id or name, or a library's JSON form");
    }
  }
  if (!problems.list.empty()) return problems.error();
  if (auto ok = induction::check_corpus(request.corpus); !ok) return ok.error();
  return request;
}

json induction_report_json(const induction::InductionReport& report, const InductionRequest& request,
                           double seconds) {
  const auto& o = request.options;
  return json{{"demonstrations", report.demonstrations},
              {"distinct", report.distinct},
              {"rules", report.rules},
              {"nonterminals", report.nonterminals},
              {"description_length", report.description_length},
              {"log_likelihood", report.log_likelihood},
              {"score", report.score},
              {"initial_score", report.initial_score},
              {"proposals", report.proposals},
              {"accepted", report.accepted},
              {"beam_levels", report.beam_levels},
              {"mcmc_steps", report.mcmc_steps},
              {"unconnectible", report.unconnectible},
              {"connectibility", request.library != nullptr},
              {"stopped", report.stopped},
              {"seconds", seconds},
              {"seed", o.seed},
              {"options",
               {{"search", induction::to_string(o.search)},
                {"beam_width", o.beam_width},
                {"expansions", o.expansions},
                {"patience", o.patience},
                {"mcmc_steps", o.mcmc_steps},
                {"mcmc_patience", o.mcmc_patience},
                {"temperature", o.temperature},
                {"max_proposals", o.max_proposals},
                {"max_chunk_length", o.max_chunk_length},
                {"likelihood_weight", o.score.likelihood_weight},
                {"prior_weight", o.score.prior_weight},
                {"dirichlet_weight", o.score.dirichlet_weight},
                {"dirichlet_alpha", o.score.dirichlet_alpha},
                {"poisson_mean", o.score.poisson_mean},
                {"em_iterations", o.score.em_iterations},
                {"k_sigma", request.reach.k_sigma}}}};
}

}  // namespace mpseq::api
