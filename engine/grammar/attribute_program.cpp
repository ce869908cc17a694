#include "engine/grammar/attribute_program.hpp"

#include <algorithm>
#include <charconv>
#include <map>
#include <set>

#include "engine/grammar/expression_evaluator.hpp"
#include "engine/grammar/expression_parser.hpp"
#include "engine/grammar/type_check.hpp"
#include "engine/grammar/validation.hpp"

namespace mpseq::grammar {
namespace {

std::string quoted(const std::string& s) {
  return "'" + s + "'";
}

bool is_identifier(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  auto start = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  if (!start(s.front())) return false;
  return std::all_of(s.begin(), s.end(), [&](char c) { return start(c) || (c >= '0' && c <= '9'); });
}

Value zero(ValueType t) {
  switch (t) {
    case ValueType::real:
      return Value::real(0.0);
    case ValueType::boolean:
      return Value::boolean(false);
    default:
      return Value::integer(0);
  }
}

std::string rule_text(const RuleSpec& r) {
  std::string s = r.lhs + " ->";
  for (const auto& x : r.rhs) s += " " + x;
  return s;
}

std::string ordinal(std::size_t k) {
  static const char* names[] = {"left side", "1st", "2nd", "3rd"};
  return k < 4 ? names[k] : std::to_string(k) + "th";
}

// One rule's statements resolved to (position, attribute index) and a time point; shared by check
// and compile so both see exactly the same program.
struct ResolvedStatement {
  Expression expression;
  std::vector<std::pair<std::size_t, std::size_t>> reads;  // per reference
  bool assigns = false;
  std::size_t target_position = 0, target_attribute = 0;
  std::size_t time = 0;
  std::string text;
};

class Analysis {
 public:
  explicit Analysis(const GrammarSpec& spec) : spec_(spec) {
    for (const auto& r : spec.rules) has_rules_.insert(r.lhs);
    declare();
    for (const auto& r : spec.rules) rules_.push_back(resolve(r));
  }

  std::vector<Problem> problems;
  std::map<std::string, std::vector<AttributeInfo>> declared;
  std::vector<std::vector<ResolvedStatement>> rules_;

  const std::vector<AttributeInfo>& of(const std::string& symbol) const {
    static const std::vector<AttributeInfo> none;
    auto it = declared.find(symbol);
    return it == declared.end() ? none : it->second;
  }

 private:
  void add(const Location& where, std::string message) {
    problems.push_back(Problem{where, std::move(message)});
  }
  void add_in(const Location& expression_where, std::size_t offset, std::string message) {
    Location at = offset_location(expression_where, offset);
    if (!at.empty() && at.front() == '/') message += " (at character " + std::to_string(offset + 1) + ")";
    add(at, std::move(message));
  }

  void declare() {
    const auto start = effective_start(spec_);
    std::map<std::pair<std::string, std::string>, Location> seen;
    for (const auto& d : spec_.attributes) {
      if (!is_identifier(d.name)) {
        add(d.where, "attribute name " + quoted(d.name) +
                         " is not valid: use letters, digits and '_', starting with a letter or '_'");
        continue;
      }
      if (!has_rules_.count(d.symbol)) {
        add(d.where, "attribute " + quoted(d.name) + " is declared on " + quoted(d.symbol) +
                         ", which is not a nonterminal (no rule has it on the left); attributes belong "
                         "to nonterminals");
        continue;
      }
      auto [it, fresh] = seen.try_emplace({d.symbol, d.name}, d.where);
      if (!fresh) {
        add(d.where, "attribute " + d.symbol + "." + d.name + " is declared twice" +
                         (it->second.empty() ? std::string() : " (first at " + it->second + ")"));
        continue;
      }
      if (d.initial && d.initial->type != d.type &&
          !(d.type == ValueType::real && d.initial->type == ValueType::integer)) {
        add(d.where, "initial value " + format_value(*d.initial) + " of " + d.symbol + "." + d.name +
                         " is not a " + to_string(d.type));
        continue;
      }
      AttributeInfo info{d.name, d.direction, d.type, d.initial};
      if (info.initial && d.type == ValueType::real) info.initial = Value::real(info.initial->as_real());
      if (d.direction == AttributeDirection::inherited && !d.initial &&
          std::find(start.begin(), start.end(), d.symbol) != start.end())
        add(d.where, "inherited attribute " + d.symbol + "." + d.name + " of start symbol " +
                         quoted(d.symbol) +
                         " needs an initial value (as in '= 0'): at the root no rule assigns it");
      declared[d.symbol].push_back(std::move(info));
    }
  }

  // The position (0 = left side, k = k-th right-hand symbol) an occurrence names, or a message.
  std::optional<std::size_t> occurrence(const RuleSpec& r, const std::string& occ, std::string& why) const {
    std::vector<std::string> symbols{r.lhs};
    symbols.insert(symbols.end(), r.rhs.begin(), r.rhs.end());
    if (!occ.empty() && occ.front() == '$') {
      std::size_t k = 0;
      auto [end, ec] = std::from_chars(occ.data() + 1, occ.data() + occ.size(), k);
      if (occ.size() < 2 || ec != std::errc() || end != occ.data() + occ.size()) {
        why = quoted(occ) +
              " is not a position; write $0 for the left side, $1 for the first symbol on the right";
        return std::nullopt;
      }
      if (k >= symbols.size()) {
        why = quoted(occ) + " is beyond the rule " + rule_text(r) + ", which has " +
              std::to_string(r.rhs.size()) + " symbol" + (r.rhs.size() == 1 ? "" : "s") + " on the right";
        return std::nullopt;
      }
      return k;
    }
    auto positions_of = [&](const std::string& s) {
      std::vector<std::size_t> out;
      for (std::size_t k = 0; k < symbols.size(); ++k)
        if (symbols[k] == s) out.push_back(k);
      return out;
    };
    auto exact = positions_of(occ);
    if (exact.size() == 1) return exact.front();
    if (exact.size() > 1) {
      why = quoted(occ) + " occurs " + std::to_string(exact.size()) + " times in " + rule_text(r) +
            "; number the occurrences from the left (" + occ + "1";
      for (std::size_t k = 1; k < exact.size(); ++k) why += ", " + occ + std::to_string(k + 1);
      why += ") or write a position such as $" + std::to_string(exact[1]);
      return std::nullopt;
    }
    std::size_t digits = occ.size();
    while (digits > 0 && occ[digits - 1] >= '0' && occ[digits - 1] <= '9') --digits;
    if (digits > 0 && digits < occ.size() && occ[digits] != '0') {
      const std::string base = occ.substr(0, digits);
      auto found = positions_of(base);
      std::size_t index = 0;
      std::from_chars(occ.data() + digits, occ.data() + occ.size(), index);
      if (!found.empty()) {
        if (index >= 1 && index <= found.size()) return found[index - 1];
        why = quoted(occ) + " names occurrence " + std::to_string(index) + " of " + quoted(base) + ", but " +
              rule_text(r) + " has " + std::to_string(found.size());
        return std::nullopt;
      }
    }
    why = quoted(occ) + " is not a symbol of the rule " + rule_text(r);
    return std::nullopt;
  }

  std::optional<std::size_t> attribute(const std::string& symbol, const std::string& name,
                                       std::string& why) const {
    const auto& list = of(symbol);
    for (std::size_t a = 0; a < list.size(); ++a)
      if (list[a].name == name) return a;
    if (list.empty()) {
      why = quoted(symbol) + " has no attributes" +
            (has_rules_.count(symbol) ? std::string(" declared") : std::string(" (terminals have none)")) +
            ", so it has no " + quoted(name);
    } else {
      why = quoted(symbol) + " has no attribute " + quoted(name) + " (declared:";
      for (std::size_t a = 0; a < list.size(); ++a) why += (a ? ", " : " ") + list[a].name;
      why += ")";
    }
    return std::nullopt;
  }

  std::vector<ResolvedStatement> resolve(const RuleSpec& r) {
    std::vector<ResolvedStatement> out;
    const std::size_t n = r.rhs.size();
    const std::size_t exit_time = 2 * n + 1;
    auto symbol_at = [&](std::size_t k) -> const std::string& { return k == 0 ? r.lhs : r.rhs[k - 1]; };
    // When a value becomes known in the pass.
    auto known_at = [&](std::size_t k, std::size_t a) {
      const bool inherited = of(symbol_at(k))[a].direction == AttributeDirection::inherited;
      if (k == 0) return inherited ? std::size_t{0} : exit_time;
      return inherited ? 2 * k - 1 : 2 * k;
    };

    // Reads and types of one expression; `reader` describes what may be read.
    auto compile_expression = [&](const std::string& text, const Location& where, ResolvedStatement& st,
                                  const std::function<std::string(std::size_t, std::size_t)>& forbidden) {
      auto parsed = parse_expression(text);
      if (!parsed.expression) {
        add_in(where, parsed.problem.offset, parsed.problem.message);
        return false;
      }
      st.expression = std::move(*parsed.expression);
      st.reads.assign(st.expression.references.size(), {0, 0});
      std::size_t k = 0;
      auto types = [&](const Reference& ref, std::string& why) -> std::optional<ValueType> {
        const std::size_t index = k++;
        auto pos = occurrence(r, ref.occurrence, why);
        if (!pos) return std::nullopt;
        auto a = attribute(symbol_at(*pos), ref.attribute, why);
        if (!a) return std::nullopt;
        if (auto no = forbidden(*pos, *a); !no.empty()) {
          why = no;
          return std::nullopt;
        }
        st.reads[index] = {*pos, *a};
        return of(symbol_at(*pos))[*a].type;
      };
      if (auto p = type_check(st.expression, types)) {
        add_in(where, p->offset, p->message);
        return false;
      }
      return true;
    };

    std::set<std::pair<std::size_t, std::size_t>> assigned;
    std::map<std::pair<std::size_t, std::size_t>, Location> first_assignment;
    for (const auto& as : r.assignments) {
      const auto dot = as.target.rfind('.');
      if (dot == std::string::npos || dot == 0 || dot + 1 == as.target.size()) {
        add(as.where,
            quoted(as.target) + " is not an attribute; assign to symbol.attribute, as in A2.max_depth");
        continue;
      }
      std::string why;
      auto pos = occurrence(r, as.target.substr(0, dot), why);
      if (!pos) {
        add(as.where, why);
        continue;
      }
      const std::string& sym = symbol_at(*pos);
      auto a = attribute(sym, as.target.substr(dot + 1), why);
      if (!a) {
        add(as.where, why);
        continue;
      }
      const AttributeInfo& info = of(sym)[*a];
      const bool inherited = info.direction == AttributeDirection::inherited;
      if (*pos == 0 && inherited) {
        add(as.where, as.target + " is inherited: the rule that uses " + quoted(sym) +
                          " gives it a value, and " + quoted(sym) + "'s own rules only read it");
        continue;
      }
      if (*pos != 0 && !inherited) {
        add(as.where, as.target + " is synthesized: the rules of " + quoted(sym) +
                          " compute it, and a rule that uses " + quoted(sym) + " only reads it");
        continue;
      }
      auto [it, fresh] = first_assignment.try_emplace({*pos, *a}, as.where);
      if (!fresh) {
        add(as.where, as.target + " is assigned twice in this rule" +
                          (it->second.empty() ? std::string() : " (first at " + it->second + ")"));
        continue;
      }
      assigned.insert({*pos, *a});
      ResolvedStatement st;
      st.assigns = true;
      st.target_position = *pos;
      st.target_attribute = *a;
      st.time = *pos == 0 ? exit_time : 2 * *pos - 1;
      st.text = as.target + " = " + as.expression;
      const std::size_t target_pos = *pos;
      auto forbidden = [&, target_pos](std::size_t k, std::size_t b) -> std::string {
        const AttributeInfo& read = of(symbol_at(k))[b];
        if (target_pos == 0) {
          if (k == 0 && read.direction == AttributeDirection::synthesized)
            return "this reads " + quoted(sym) + "'s own synthesized attribute " + quoted(read.name) +
                   ", a result of this rule like " + as.target + "; compute both from the children";
          return "";
        }
        if (k == target_pos && read.direction == AttributeDirection::inherited)
          return "the inherited value " + quoted(read.name) + " of the same " + ordinal(k) +
                 " symbol is assigned in this rule too; compute it from the left side or the symbols before";
        if (known_at(k, b) > 2 * target_pos - 1) {
          if (k == 0)
            return "the left side's synthesized " + quoted(read.name) +
                   " is computed only after all children";
          return "inherited attribute " + as.target + " is read before it can be known: it needs " +
                 quoted(read.name) + " of the " + ordinal(k) + " symbol (" + symbol_at(k) +
                 "), which is evaluated after the " + ordinal(target_pos) +
                 "; a single left-to-right pass knows only the left side and the symbols before";
        }
        return "";
      };
      if (!compile_expression(as.expression, as.where_expression, st, forbidden)) continue;
      const auto t = st.expression.nodes[st.expression.root].type;
      if (!(t == info.type || (info.type == ValueType::real && t == ValueType::integer))) {
        add(as.where_expression, "type mismatch: " + as.target + " is " + to_string(info.type) +
                                     " but the expression gives " + (t == ValueType::integer ? "an " : "a ") +
                                     to_string(t));
        continue;
      }
      out.push_back(std::move(st));
    }
    for (const auto& c : r.conditions) {
      ResolvedStatement st;
      st.text = "cond(" + c.expression + ")";
      if (!compile_expression(c.expression, c.where, st,
                              [](std::size_t, std::size_t) { return std::string(); }))
        continue;
      if (st.expression.nodes[st.expression.root].type != ValueType::boolean) {
        add(c.where,
            "a condition must be a bool (a comparison such as A.n > 0), not " +
                std::string(st.expression.nodes[st.expression.root].type == ValueType::integer ? "an "
                                                                                               : "a ") +
                to_string(st.expression.nodes[st.expression.root].type));
        continue;
      }
      std::size_t time = 0;
      for (auto [k, a] : st.reads) time = std::max(time, known_at(k, a));
      st.time = time;
      out.push_back(std::move(st));
    }

    // What no statement assigns needs an initial value.
    for (std::size_t k = 0; k <= n; ++k) {
      const auto& list = of(symbol_at(k));
      for (std::size_t a = 0; a < list.size(); ++a) {
        const bool inherited = list[a].direction == AttributeDirection::inherited;
        if ((k == 0) == inherited || list[a].initial || assigned.count({k, a})) continue;
        add(r.where, "the rule " + rule_text(r) + " does not assign " +
                         (k == 0 ? std::string("its ") : std::string()) +
                         (inherited ? "inherited " : "synthesized ") + "attribute " + symbol_at(k) + "." +
                         list[a].name + (k == 0 ? "" : " of its " + ordinal(k) + " symbol") +
                         "; assign it or give it an initial value in its declaration");
      }
    }
    std::stable_sort(out.begin(), out.end(), [](const ResolvedStatement& x, const ResolvedStatement& y) {
      return x.time < y.time || (x.time == y.time && x.assigns && !y.assigns);
    });
    return out;
  }

  const GrammarSpec& spec_;
  std::set<std::string> has_rules_;
};

}  // namespace

const char* to_string(AttributeDirection direction) {
  return direction == AttributeDirection::inherited ? "inherited" : "synthesized";
}

bool GrammarSpec::has_user_attributes() const {
  if (!attributes.empty()) return true;
  for (const auto& r : rules)
    if (!r.assignments.empty() || !r.conditions.empty()) return true;
  return false;
}

Location offset_location(const Location& where, std::size_t offset) {
  const auto colon = where.find(':');
  if (colon == std::string::npos || where.empty() || where.front() == '/') return where;
  std::size_t column = 0;
  auto [end, ec] = std::from_chars(where.data() + colon + 1, where.data() + where.size(), column);
  if (ec != std::errc() || end != where.data() + where.size()) return where;
  return where.substr(0, colon + 1) + std::to_string(column + offset);
}

std::vector<Problem> AttributeProgram::check(const GrammarSpec& spec) {
  if (!spec.has_user_attributes()) return {};
  return Analysis(spec).problems;
}

std::shared_ptr<const AttributeProgram> AttributeProgram::compile(const GrammarSpec& spec,
                                                                  const Grammar& grammar) {
  if (!spec.has_user_attributes()) return nullptr;
  Analysis analysis(spec);
  auto program = std::make_shared<AttributeProgram>();
  program->attributes_.resize(grammar.symbol_count());
  for (const auto& [symbol, list] : analysis.declared)
    if (auto id = grammar.find(symbol)) program->attributes_[*id] = list;
  for (RuleId r = 0; r < grammar.rules().size(); ++r) {
    const Rule& rule = grammar.rule(r);
    CompiledRule compiled;
    std::vector<SymbolId> symbols{rule.lhs};
    symbols.insert(symbols.end(), rule.rhs.begin(), rule.rhs.end());
    std::uint32_t offset = 0;
    for (SymbolId s : symbols) {
      compiled.offset.push_back(offset);
      for (const auto& info : program->attributes_[s])
        compiled.blank.push_back(info.initial.value_or(zero(info.type)));
      offset += static_cast<std::uint32_t>(program->attributes_[s].size());
    }
    compiled.offset.push_back(offset);
    compiled.at.resize(2 * rule.rhs.size() + 2);
    for (auto& st : analysis.rules_[r]) {
      Statement out;
      out.expression = std::move(st.expression);
      for (auto [k, a] : st.reads) out.slots.push_back(compiled.offset[k] + static_cast<std::uint32_t>(a));
      out.assigns = st.assigns;
      if (st.assigns) {
        out.target = compiled.offset[st.target_position] + static_cast<std::uint32_t>(st.target_attribute);
        out.target_type = program->attributes_[symbols[st.target_position]][st.target_attribute].type;
      }
      out.text = std::move(st.text);
      compiled.at[st.time].push_back(std::move(out));
    }
    program->rules_.push_back(std::move(compiled));
  }
  return program;
}

std::vector<Value> AttributeProgram::root_values(SymbolId s) const {
  std::vector<Value> out;
  for (const auto& info : attributes_[s]) out.push_back(info.initial.value_or(zero(info.type)));
  return out;
}

AttributeProgram::Verdict AttributeProgram::run(const CompiledRule& rule, std::size_t time,
                                                Frame& frame) const {
  for (const auto& st : rule.at[time]) {
    auto v = grammar::evaluate(st.expression, [&](std::uint32_t k) { return frame.slots[st.slots[k]]; });
    if (!v) return Verdict{false, st.text + ": " + v.error().message};
    if (st.assigns) {
      frame.slots[st.target] = st.target_type == ValueType::real ? Value::real(v->as_real()) : *v;
    } else if (!v->b) {
      return Verdict{false, st.text + " is false"};
    }
  }
  return {};
}

AttributeProgram::Verdict AttributeProgram::enter(RuleId rule, std::span<const Value> lhs, Frame& out) const {
  const CompiledRule& c = rules_[rule];
  out.rule = rule;
  out.next = 0;
  out.slots = c.blank;
  for (std::size_t i = 0; i < lhs.size() && i < c.offset[1]; ++i) out.slots[i] = lhs[i];
  return run(c, 0, out);
}

AttributeProgram::Verdict AttributeProgram::before_child(Frame& frame) const {
  return run(rules_[frame.rule], 2 * (frame.next + 1) - 1, frame);
}

std::span<const Value> AttributeProgram::child_values(const Frame& frame) const {
  const CompiledRule& c = rules_[frame.rule];
  const std::size_t k = frame.next + 1;
  return std::span<const Value>(frame.slots).subspan(c.offset[k], c.offset[k + 1] - c.offset[k]);
}

AttributeProgram::Verdict AttributeProgram::after_child(Frame& frame, std::span<const Value> child) const {
  const CompiledRule& c = rules_[frame.rule];
  const std::size_t k = frame.next + 1;
  for (std::size_t i = 0; i < child.size() && c.offset[k] + i < c.offset[k + 1]; ++i)
    frame.slots[c.offset[k] + i] = child[i];
  frame.next = static_cast<std::uint32_t>(k);
  return run(c, 2 * k, frame);
}

AttributeProgram::Verdict AttributeProgram::exit(Frame& frame) const {
  const CompiledRule& c = rules_[frame.rule];
  return run(c, c.at.size() - 1, frame);
}

AttributeProgram::Verdict AttributeProgram::evaluate(const Grammar& grammar, Derivation& derivation) const {
  if (derivation.empty() || !derivation.nodes[0].rule) return {};
  struct Open {
    std::uint32_t node;
    Frame frame;
  };
  auto failed = [&](std::uint32_t node, Verdict v) {
    v.reason = "in a rule of '" + grammar.symbol_name(derivation.nodes[node].symbol) + "': " + v.reason;
    return v;
  };
  std::vector<Open> path(1);
  path[0].node = 0;
  const auto root = root_values(derivation.nodes[0].symbol);
  if (auto v = enter(*derivation.nodes[0].rule, root, path[0].frame); !v.ok) return failed(0, v);
  while (!path.empty()) {
    Open& top = path.back();
    auto& node = derivation.nodes[top.node];
    if (top.frame.next == node.children.size()) {
      if (auto v = exit(top.frame); !v.ok) return failed(top.node, v);
      const auto own = node_values(top.frame);
      node.attributes.assign(own.begin(), own.end());
      const std::vector<Value> done(own.begin(), own.end());
      path.pop_back();
      if (!path.empty())
        if (auto v = after_child(path.back().frame, done); !v.ok) return failed(path.back().node, v);
      continue;
    }
    if (auto v = before_child(top.frame); !v.ok) return failed(top.node, v);
    const std::uint32_t child = node.children[top.frame.next];
    if (!derivation.nodes[child].rule) {
      if (auto v = after_child(top.frame, {}); !v.ok) return failed(top.node, v);
      continue;
    }
    Open next;
    next.node = child;
    if (auto v = enter(*derivation.nodes[child].rule, child_values(top.frame), next.frame); !v.ok)
      return failed(child, v);
    path.push_back(std::move(next));
  }
  return {};
}

std::span<const Value> AttributeProgram::node_values(const Frame& frame) const {
  const CompiledRule& c = rules_[frame.rule];
  return std::span<const Value>(frame.slots).subspan(0, c.offset[1]);
}

}  // namespace mpseq::grammar
