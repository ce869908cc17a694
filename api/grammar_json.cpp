#include "api/grammar_json.hpp"

#include <cmath>
#include <set>

#include "api/json_body.hpp"
#include "engine/grammar/limits.hpp"
#include "engine/grammar/names.hpp"
#include "engine/grammar/nltk_import.hpp"
#include "engine/grammar/notation.hpp"
#include "engine/grammar/validation.hpp"

namespace mpseq::api {
namespace {

using nlohmann::json;
namespace limits = grammar::limits;

Error invalid_with(const std::string& what, std::vector<Problem> problems,
                   ErrorCode code = ErrorCode::invalid_input) {
  std::string summary = what;
  if (!problems.empty()) {
    const auto& first = problems.front();
    summary += ": " + (first.where.empty() ? "" : first.where + ": ") + first.message;
    if (problems.size() > 1) summary += " (and " + std::to_string(problems.size() - 1) + " more)";
  }
  return Error{code, std::move(summary), std::move(problems)};
}

class SpecReader {
 public:
  Expected<grammar::GrammarSpec> run(const json& j) {
    if (!j.is_object())
      return invalid_with("invalid grammar", {{"", "a grammar is a JSON object with \"rules\""}});
    for (const auto& [key, value] : j.items()) {
      (void)value;
      if (key != "name" && key != "start" && key != "rules" && key != "terminals" && key != "id")
        add(pointer_append("", key), "unknown member; a grammar has name, start, rules and terminals");
    }
    if (j.contains("name")) read_grammar_name(j["name"]);
    if (j.contains("rules"))
      read_rules(j["rules"]);
    else
      add("/rules", "is required");
    if (j.contains("start")) read_start(j["start"]);
    if (j.contains("terminals")) read_terminals(j["terminals"]);
    if (!problems_.empty()) return invalid_with("invalid grammar", std::move(problems_), code_);
    if (!j.contains("start")) spec_.start = grammar::effective_start(spec_);
    return std::move(spec_);
  }

 private:
  void add(std::string where, std::string message) {
    if (problems_.size() < limits::kMaxProblems) problems_.push_back({std::move(where), std::move(message)});
  }
  void limit(std::string where, std::string message) {
    code_ = ErrorCode::limit_exceeded;
    add(std::move(where), std::move(message));
  }

  bool read_name(const json& j, const std::string& where, std::string& out) {
    if (!j.is_string()) {
      add(where, "must be a string");
      return false;
    }
    const auto& s = j.get_ref<const std::string&>();
    if (auto defect = grammar::name_defect(s); !defect.empty()) {
      add(where, "'" + s.substr(0, 64) + "' " + std::string(defect));
      return false;
    }
    out = s;
    return true;
  }

  void read_grammar_name(const json& j) {
    if (j.is_string() && j.get_ref<const std::string&>().empty()) return;  // no name
    read_name(j, "/name", spec_.name);
  }

  void read_rules(const json& j) {
    if (!j.is_array()) return add("/rules", "must be an array of rules");
    if (j.size() > limits::kMaxRules)
      return limit("/rules", "more than " + std::to_string(limits::kMaxRules) + " rules");
    std::set<std::string> symbols;
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::string at = pointer_append("/rules", i);
      const json& r = j[i];
      if (!r.is_object()) {
        add(at, "must be an object {\"lhs\", \"rhs\", \"p\"}");
        continue;
      }
      grammar::RuleSpec rule;
      rule.where = at;
      rule.where_p = pointer_append(at, "p");
      for (const auto& [key, value] : r.items()) {
        (void)value;
        if (key != "lhs" && key != "rhs" && key != "p")
          add(pointer_append(at, key), "unknown member; a rule has lhs, rhs and p");
      }
      if (!r.contains("lhs"))
        add(pointer_append(at, "lhs"), "is required");
      else if (read_name(r["lhs"], pointer_append(at, "lhs"), rule.lhs))
        symbols.insert(rule.lhs);
      if (!r.contains("rhs")) {
        add(pointer_append(at, "rhs"), "is required");
      } else if (!r["rhs"].is_array()) {
        add(pointer_append(at, "rhs"), "must be an array of symbols");
      } else if (r["rhs"].empty()) {
        add(pointer_append(at, "rhs"), "is empty; every rule needs at least one symbol");
      } else if (r["rhs"].size() > limits::kMaxRhsLength) {
        limit(pointer_append(at, "rhs"), "more than " + std::to_string(limits::kMaxRhsLength) + " symbols");
      } else {
        const json& rhs = r["rhs"];
        for (std::size_t k = 0; k < rhs.size(); ++k) {
          std::string s;
          if (read_name(rhs[k], pointer_append(pointer_append(at, "rhs"), k), s)) symbols.insert(s);
          rule.rhs.push_back(std::move(s));
        }
      }
      if (r.contains("p")) {
        const json& p = r["p"];
        if (!p.is_number())
          add(rule.where_p, "must be a number");
        else
          rule.p = p.get<double>();
      }
      if (symbols.size() > limits::kMaxSymbols) {
        limit("/rules", "more than " + std::to_string(limits::kMaxSymbols) + " distinct symbols");
        return;
      }
      spec_.rules.push_back(std::move(rule));
    }
  }

  void read_start(const json& j) {
    spec_.where_start = "/start";
    if (!j.is_array()) return add("/start", "must be an array of start symbols");
    if (j.empty()) return add("/start", "is empty; leave it out for the default start symbol");
    if (j.size() > limits::kMaxStartSymbols)
      return limit("/start", "more than " + std::to_string(limits::kMaxStartSymbols) + " start symbols");
    std::set<std::string> seen;
    for (std::size_t i = 0; i < j.size(); ++i) {
      std::string s;
      const std::string at = pointer_append("/start", i);
      if (!read_name(j[i], at, s)) continue;
      if (!seen.insert(s).second)
        add(at, "start symbol '" + s + "' is listed twice");
      else
        spec_.start.push_back(std::move(s));
    }
  }

  void read_terminals(const json& j) {
    if (!j.is_object()) return add("/terminals", "must be an object from terminal name to its attributes");
    if (j.size() > limits::kMaxSymbols)
      return limit("/terminals", "more than " + std::to_string(limits::kMaxSymbols) + " entries");
    for (const auto& [name, value] : j.items()) {
      const std::string at = pointer_append("/terminals", name);
      if (auto defect = grammar::name_defect(name); !defect.empty()) {
        add(at, "terminal name '" + name.substr(0, 64) + "' " + std::string(defect));
        continue;
      }
      if (!value.is_object()) {
        add(at, "must be an object {\"primitive\", \"keywords\"}");
        continue;
      }
      grammar::TerminalAttributes attributes{name, {}};
      for (const auto& [key, v] : value.items()) {
        (void)v;
        if (key != "primitive" && key != "keywords")
          add(pointer_append(at, key), "unknown member; terminal attributes are primitive and keywords");
      }
      if (value.contains("primitive"))
        read_name(value["primitive"], pointer_append(at, "primitive"), attributes.primitive);
      if (value.contains("keywords")) {
        const json& k = value["keywords"];
        const std::string kat = pointer_append(at, "keywords");
        if (!k.is_array()) {
          add(kat, "must be an array of keywords");
        } else if (k.size() > limits::kMaxKeywords) {
          limit(kat, "more than " + std::to_string(limits::kMaxKeywords) + " keywords");
        } else {
          for (std::size_t i = 0; i < k.size(); ++i) {
            std::string keyword;
            if (read_name(k[i], pointer_append(kat, i), keyword))
              attributes.keywords.push_back(std::move(keyword));
          }
        }
      }
      spec_.terminals[name] = std::move(attributes);
      spec_.terminal_where[name] = at;
    }
  }

  grammar::GrammarSpec spec_;
  std::vector<Problem> problems_;
  ErrorCode code_ = ErrorCode::invalid_input;
};

Expected<std::shared_ptr<const grammar::Grammar>> validate_and_build(grammar::GrammarSpec spec) {
  if (auto problems = grammar::validate(spec); !problems.empty())
    return invalid_with(problems.size() == 1
                            ? "the grammar has a problem"
                            : "the grammar has " + std::to_string(problems.size()) + " problems",
                        std::move(problems));
  auto built = grammar::Grammar::build(std::move(spec));
  if (!built) return built.take_error();
  return std::make_shared<const grammar::Grammar>(std::move(*built));
}

}  // namespace

const char* to_string(GrammarFormat format) {
  switch (format) {
    case GrammarFormat::automatic:
      return "automatic";
    case GrammarFormat::text:
      return "text";
    case GrammarFormat::nltk:
      return "nltk";
    case GrammarFormat::json:
      return "json";
  }
  return "automatic";
}

Expected<grammar::GrammarSpec> grammar_spec_from_json(const nlohmann::json& json) {
  return SpecReader().run(json);
}

nlohmann::json grammar_to_json(const grammar::GrammarSpec& spec) {
  json rules = json::array();
  for (const auto& r : spec.rules) rules.push_back({{"lhs", r.lhs}, {"rhs", r.rhs}, {"p", r.p}});
  json terminals = json::object();
  for (const auto& [name, attributes] : spec.terminals)
    terminals[name] = {{"primitive", attributes.primitive}, {"keywords", attributes.keywords}};
  return {{"name", spec.name},
          {"start", grammar::effective_start(spec)},
          {"rules", std::move(rules)},
          {"terminals", std::move(terminals)}};
}

std::string grammar_to_text(const grammar::GrammarSpec& spec) {
  return grammar::print_notation(spec);
}

GrammarFormat detect_grammar_format(std::string_view document) {
  std::size_t i = document.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
  while (i < document.size() &&
         (document[i] == ' ' || document[i] == '\t' || document[i] == '\n' || document[i] == '\r'))
    ++i;
  if (i < document.size() && (document[i] == '{' || document[i] == '[')) return GrammarFormat::json;
  return grammar::looks_like_nltk(document) ? GrammarFormat::nltk : GrammarFormat::text;
}

Expected<grammar::GrammarSpec> read_grammar_spec(std::string_view document, GrammarFormat format,
                                                 GrammarFormat* detected) {
  if (document.size() > limits::kMaxDocumentBytes)
    return Error{ErrorCode::limit_exceeded,
                 "the grammar is " + std::to_string(document.size()) + " bytes; the limit is " +
                     std::to_string(limits::kMaxDocumentBytes) + " bytes (8 MiB)",
                 {Problem{"", "document larger than 8 MiB"}}};
  if (format == GrammarFormat::automatic) format = detect_grammar_format(document);
  if (detected) *detected = format;
  switch (format) {
    case GrammarFormat::json: {
      auto j = parse_json_body(document);
      if (!j) return j.take_error();
      return grammar_spec_from_json(*j);
    }
    case GrammarFormat::nltk:
      return grammar::import_nltk(document);
    default:
      return grammar::parse_notation(document);
  }
}

Expected<std::shared_ptr<const grammar::Grammar>> load_grammar(std::string_view document,
                                                               GrammarFormat format) {
  auto spec = read_grammar_spec(document, format);
  if (!spec) return spec.take_error();
  return validate_and_build(std::move(*spec));
}

Expected<std::shared_ptr<const grammar::Grammar>> load_grammar(std::string_view document) {
  return load_grammar(document, GrammarFormat::automatic);
}

Expected<std::shared_ptr<const grammar::Grammar>> grammar_from_json(const nlohmann::json& json) {
  auto spec = grammar_spec_from_json(json);
  if (!spec) return spec.take_error();
  return validate_and_build(std::move(*spec));
}

nlohmann::json derivation_to_json(const grammar::Grammar& g, const grammar::Derivation& d) {
  if (d.empty()) return nullptr;
  // Children before parents (reverse preorder), so each node's JSON is complete when its parent
  // takes it: no recursion, however deep the tree.
  std::vector<std::uint32_t> order;
  order.reserve(d.nodes.size());
  std::vector<std::uint32_t> stack{0};
  while (!stack.empty()) {
    const auto i = stack.back();
    stack.pop_back();
    order.push_back(i);
    for (auto c : d.nodes[i].children) stack.push_back(c);
  }
  std::vector<json> built(d.nodes.size());
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const auto& node = d.nodes[*it];
    json out = {{"symbol", g.symbol_name(node.symbol)}};
    if (node.rule) {
      out["kind"] = "nonterminal";
      out["rule"] = *node.rule;
      out["p"] = node.p;
      json children = json::array();
      for (auto c : node.children) children.push_back(std::move(built[c]));
      out["children"] = std::move(children);
    } else {
      out["kind"] = "terminal";
      if (g.is_terminal(node.symbol)) {
        const auto& attributes = g.terminal(node.symbol);
        out["primitive"] = attributes.primitive;
        if (!attributes.keywords.empty()) out["keywords"] = attributes.keywords;
      }
    }
    built[*it] = std::move(out);
  }
  return std::move(built[0]);
}

}  // namespace mpseq::api
