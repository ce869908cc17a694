#include "api/grammar_json.hpp"

#include <cmath>
#include <set>

#include "api/json_body.hpp"
#include "engine/grammar/attribute_program.hpp"
#include "engine/grammar/limits.hpp"
#include "engine/grammar/names.hpp"
#include "engine/grammar/nltk_import.hpp"
#include "engine/grammar/notation.hpp"
#include "engine/grammar/text_source.hpp"
#include "engine/grammar/validation.hpp"

namespace mpseq::api {
namespace {

using nlohmann::json;

json value_to_json(const grammar::Value& v) {
  switch (v.type) {
    case grammar::ValueType::integer: return v.i;
    case grammar::ValueType::real: return v.r;
    case grammar::ValueType::boolean: return v.b;
  }
  return nullptr;
}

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
      if (key != "name" && key != "start" && key != "rules" && key != "terminals" && key != "id" &&
          key != "attributes")
        add(pointer_append("", key), "unknown member; a grammar has name, start, rules, terminals and attributes");
    }
    if (j.contains("name")) read_grammar_name(j["name"]);
    if (j.contains("rules"))
      read_rules(j["rules"]);
    else
      add("/rules", "is required");
    if (j.contains("start")) read_start(j["start"]);
    if (j.contains("terminals")) read_terminals(j["terminals"]);
    if (j.contains("attributes")) read_attributes(j["attributes"]);
    if (!problems_.empty()) return invalid_with("invalid grammar", std::move(problems_), code_);
    if (!j.contains("start")) spec_.start = grammar::effective_start(spec_);
    return std::move(spec_);
  }

 private:
  void add(std::string where, std::string message) {
    if (problems_.size() < grammar::limits::kMaxProblems)
      problems_.push_back({std::move(where), std::move(message)});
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
    if (j.size() > grammar::limits::kMaxRules)
      return limit("/rules", "more than " + std::to_string(grammar::limits::kMaxRules) + " rules");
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
        if (key != "lhs" && key != "rhs" && key != "p" && key != "assign" && key != "conditions")
          add(pointer_append(at, key), "unknown member; a rule has lhs, rhs, p, assign and conditions");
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
      } else if (r["rhs"].size() > grammar::limits::kMaxRhsLength) {
        limit(pointer_append(at, "rhs"),
              "more than " + std::to_string(grammar::limits::kMaxRhsLength) + " symbols");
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
      if (r.contains("assign")) read_assignments(r["assign"], pointer_append(at, "assign"), rule);
      if (r.contains("conditions")) read_conditions(r["conditions"], pointer_append(at, "conditions"), rule);
      if (symbols.size() > grammar::limits::kMaxSymbols) {
        limit("/rules", "more than " + std::to_string(grammar::limits::kMaxSymbols) + " distinct symbols");
        return;
      }
      spec_.rules.push_back(std::move(rule));
    }
  }

  // An expression's text: a string the expression language can hold (its parser checks the rest).
  bool read_expression(const json& j, const std::string& where, std::string& out) {
    if (!j.is_string()) {
      add(where, "must be a string holding an expression, such as \"A1.max_depth - 1\"");
      return false;
    }
    const auto& s = j.get_ref<const std::string&>();
    if (s.size() > grammar::limits::kMaxExpressionBytes) {
      limit(where, "longer than " + std::to_string(grammar::limits::kMaxExpressionBytes) + " bytes");
      return false;
    }
    if (s.empty() || s.front() == ' ' || s.back() == ' ' || s.find_first_of("\t\n\r#") != std::string::npos) {
      add(where, s.empty() ? "is empty" : "must not be empty, start or end with a space, or hold tabs, line breaks or '#'");
      return false;
    }
    out = s;
    return true;
  }

  void read_assignments(const json& j, const std::string& at, grammar::RuleSpec& rule) {
    if (!j.is_array()) return add(at, "must be an array of {\"target\", \"value\"}");
    if (j.size() > grammar::limits::kMaxStatements)
      return limit(at, "more than " + std::to_string(grammar::limits::kMaxStatements) + " assignments");
    for (std::size_t k = 0; k < j.size(); ++k) {
      const std::string where = pointer_append(at, k);
      const json& a = j[k];
      if (!a.is_object()) {
        add(where, "must be an object {\"target\": \"A2.depth\", \"value\": \"A1.depth + 1\"}");
        continue;
      }
      for (const auto& [key, value] : a.items()) {
        (void)value;
        if (key != "target" && key != "value") add(pointer_append(where, key), "unknown member; an assignment has target and value");
      }
      grammar::AttributeAssignment out;
      out.where = pointer_append(where, "target");
      out.where_expression = pointer_append(where, "value");
      bool ok = true;
      if (!a.contains("target")) {
        add(out.where, "is required");
        ok = false;
      } else if (!a["target"].is_string() || a["target"].get_ref<const std::string&>().empty() ||
                 a["target"].get_ref<const std::string&>().size() > grammar::limits::kMaxReferenceBytes) {
        add(out.where, "must be a reference such as \"A2.max_depth\"");
        ok = false;
      } else {
        out.target = a["target"].get<std::string>();
        for (char c : out.target)
          if (!(grammar::is_name_char(c) || c == '$')) {
            add(out.where, "must be a reference such as \"A2.max_depth\" (names, '.' and '$' only)");
            ok = false;
            break;
          }
      }
      if (!a.contains("value")) {
        add(out.where_expression, "is required");
        ok = false;
      } else {
        ok = read_expression(a["value"], out.where_expression, out.expression) && ok;
      }
      if (ok) rule.assignments.push_back(std::move(out));
    }
  }

  void read_conditions(const json& j, const std::string& at, grammar::RuleSpec& rule) {
    if (!j.is_array()) return add(at, "must be an array of expressions");
    if (j.size() > grammar::limits::kMaxStatements)
      return limit(at, "more than " + std::to_string(grammar::limits::kMaxStatements) + " conditions");
    for (std::size_t k = 0; k < j.size(); ++k) {
      grammar::AttributeCondition c;
      c.where = pointer_append(at, k);
      if (read_expression(j[k], c.where, c.expression)) rule.conditions.push_back(std::move(c));
    }
  }

  void read_attributes(const json& j) {
    if (!j.is_array()) return add("/attributes", "must be an array of attribute declarations");
    if (j.size() > grammar::limits::kMaxDeclarations)
      return limit("/attributes",
                   "more than " + std::to_string(grammar::limits::kMaxDeclarations) + " declarations");
    for (std::size_t k = 0; k < j.size(); ++k) {
      const std::string at = pointer_append("/attributes", k);
      const json& d = j[k];
      if (!d.is_object()) {
        add(at, "must be an object {\"symbol\", \"name\", \"direction\", \"type\", \"initial\"?}");
        continue;
      }
      for (const auto& [key, value] : d.items()) {
        (void)value;
        if (key != "symbol" && key != "name" && key != "direction" && key != "type" && key != "initial")
          add(pointer_append(at, key), "unknown member; a declaration has symbol, name, direction, type and initial");
      }
      grammar::AttributeDeclaration out;
      out.where = at;
      bool ok = true;
      for (const char* key : {"symbol", "name", "direction", "type"})
        if (!d.contains(key)) {
          add(pointer_append(at, key), "is required");
          ok = false;
        }
      if (!ok) continue;
      ok = read_name(d["symbol"], pointer_append(at, "symbol"), out.symbol);
      if (!d["name"].is_string())
        ok = (add(pointer_append(at, "name"), "must be a string"), false);
      else
        out.name = d["name"].get<std::string>();
      const std::string direction = d["direction"].is_string() ? d["direction"].get<std::string>() : "";
      if (direction == "inherited")
        out.direction = grammar::AttributeDirection::inherited;
      else if (direction == "synthesized")
        out.direction = grammar::AttributeDirection::synthesized;
      else
        ok = (add(pointer_append(at, "direction"), "must be \"inherited\" or \"synthesized\""), false);
      auto type = d["type"].is_string() ? grammar::value_type_named(d["type"].get<std::string>()) : std::nullopt;
      if (!type) {
        add(pointer_append(at, "type"), "must be \"int\", \"real\" or \"bool\"");
        continue;
      }
      out.type = *type;
      if (d.contains("initial")) {
        const json& v = d["initial"];
        const std::string vat = pointer_append(at, "initial");
        if (out.type == grammar::ValueType::boolean && v.is_boolean())
          out.initial = grammar::Value::boolean(v.get<bool>());
        else if (out.type == grammar::ValueType::integer && v.is_number_integer() &&
                 (v.is_number_unsigned() ? v.get<std::uint64_t>() <= static_cast<std::uint64_t>(INT64_MAX) : true))
          out.initial = grammar::Value::integer(v.get<std::int64_t>());
        else if (out.type == grammar::ValueType::real && v.is_number() && std::isfinite(v.get<double>()))
          out.initial = grammar::Value::real(v.get<double>());
        else
          ok = (add(vat, std::string("must be ") + (out.type == grammar::ValueType::integer ? "an int" : "a ") +
                             (out.type == grammar::ValueType::integer ? "" : grammar::to_string(out.type)) +
                             ", the attribute's type"),
                false);
      }
      if (ok) spec_.attributes.push_back(std::move(out));
    }
  }

  void read_start(const json& j) {
    spec_.where_start = "/start";
    if (!j.is_array()) return add("/start", "must be an array of start symbols");
    if (j.empty()) return add("/start", "is empty; leave it out for the default start symbol");
    if (j.size() > grammar::limits::kMaxStartSymbols)
      return limit("/start",
                   "more than " + std::to_string(grammar::limits::kMaxStartSymbols) + " start symbols");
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
    if (j.size() > grammar::limits::kMaxSymbols)
      return limit("/terminals", "more than " + std::to_string(grammar::limits::kMaxSymbols) + " entries");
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
        } else if (k.size() > grammar::limits::kMaxKeywords) {
          limit(kat, "more than " + std::to_string(grammar::limits::kMaxKeywords) + " keywords");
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
  if (auto problems = grammar::validate(spec); !problems.empty()) {
    // The summary first: function arguments are evaluated in no set order, so counting the
    // problems in the same call that moves them away could count an empty vector.
    std::string summary = problems.size() == 1 ? "the grammar has a problem"
                                               : "the grammar has " + std::to_string(problems.size()) + " problems";
    return invalid_with(summary, std::move(problems));
  }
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
  for (const auto& r : spec.rules) {
    json rule = {{"lhs", r.lhs}, {"rhs", r.rhs}, {"p", r.p}};
    // User attributes only where there are some, so plain grammars keep their content hashes.
    if (!r.assignments.empty()) {
      json assign = json::array();
      for (const auto& a : r.assignments) assign.push_back({{"target", a.target}, {"value", a.expression}});
      rule["assign"] = std::move(assign);
    }
    if (!r.conditions.empty()) {
      json conditions = json::array();
      for (const auto& c : r.conditions) conditions.push_back(c.expression);
      rule["conditions"] = std::move(conditions);
    }
    rules.push_back(std::move(rule));
  }
  json terminals = json::object();
  for (const auto& [name, attributes] : spec.terminals)
    terminals[name] = {{"primitive", attributes.primitive}, {"keywords", attributes.keywords}};
  json out = {{"name", spec.name},
              {"start", grammar::effective_start(spec)},
              {"rules", std::move(rules)},
              {"terminals", std::move(terminals)}};
  if (!spec.attributes.empty()) {
    json attributes = json::array();
    for (const auto& d : spec.attributes) {
      json decl = {{"symbol", d.symbol}, {"name", d.name}, {"direction", grammar::to_string(d.direction)},
                   {"type", grammar::to_string(d.type)}};
      if (d.initial) decl["initial"] = value_to_json(*d.initial);
      attributes.push_back(std::move(decl));
    }
    out["attributes"] = std::move(attributes);
  }
  return out;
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
  if (auto size = grammar::check_document_size(document.size(), ""); !size) return size.error();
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
      if (const auto* program = g.attributes(); program && !node.attributes.empty()) {
        json values = json::object();
        const auto declared = program->attributes_of(node.symbol);
        for (std::size_t k = 0; k < declared.size() && k < node.attributes.size(); ++k)
          values[declared[k].name] = value_to_json(node.attributes[k]);
        out["attributes"] = std::move(values);
      }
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
