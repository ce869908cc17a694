// api::sequence_result_text against an independent writer, a nlohmann::json tree of the result built
// member by member (the reference below): the same value on real evaluation
// results and on hand-made edge cases, doubles bit for bit, members in the same (sorted) order, and
// no recursion on a 100 000-level parse tree. Also JsonWriter's numbers and strings on their own.
#include <gtest/gtest.h>
#include <pthread.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/array_text_cache.hpp"
#include "api/json_text.hpp"
#include "api/json_writer.hpp"
#include "api/library_json.hpp"
#include "api/limits.hpp"
#include "api/sequence_json.hpp"
#include "api/sequence_result_text.hpp"
#include "engine/core/random.hpp"
#include "engine/evaluation/evaluate.hpp"
#include "engine/grammar/attribute_program.hpp"
#include "support/evaluation/pick_and_place.hpp"

namespace mpseq::api {
namespace {

using nlohmann::json;

// ---- The reference: results as a nlohmann::json tree, built apart from the writer it checks.
json partial_point_to_json(const primitives::Point& p, const std::vector<std::string>& dims) {
  json out = json::object();
  for (std::size_t i = 0; i < p.dims.size(); ++i) {
    const auto d = static_cast<std::size_t>(p.dims[i]);
    if (d < dims.size()) out[dims[d]] = p.values[static_cast<Eigen::Index>(i)];
  }
  return out;
}

json attributes_to_json(const evaluation::AttributeSummary& s, const SequenceRequest& resolved) {
  json targets = json::object();
  for (std::size_t i = 0; i < s.targets_left.size(); ++i)
    targets[resolved.request.targets[i].key] = s.targets_left[i];
  return {{"transition", partial_point_to_json(*s.transition, resolved.library->dims)},
          {"viapoints", s.viapoints_left},
          {"targets", std::move(targets)}};
}

json consumed_to_json(const evaluation::Consumed& c, const std::vector<std::string>& dims) {
  json out = {{"kind", c.kind == evaluation::Consumed::Kind::target ? "target" : "viapoint"},
              {"index", c.index},
              {"point", partial_point_to_json(c.point, dims)},
              {"phase", c.phase},
              {"distance", c.distance}};
  if (c.kind == evaluation::Consumed::Kind::target) out["keyword"] = c.keyword;
  if (!c.label.empty()) out["label"] = c.label;
  return out;
}

json step_to_json(const evaluation::Step& step, const SequenceRequest& resolved) {
  const auto& dims = resolved.library->dims;
  json consumed = json::array();
  for (const auto& c : step.consumed) consumed.push_back(consumed_to_json(c, dims));
  json out = {{"terminal", resolved.grammar->symbol_name(step.terminal)},
              {"primitive", step.primitive},
              {"start", point_to_json(step.start, dims)},
              {"end", point_to_json(step.end, dims)},
              {"consumed", std::move(consumed)}};
  if (!step.trajectory.phase.empty()) out["trajectory"] = trajectory_to_json(step.trajectory, dims);
  return out;
}

// Nested nodes built bottom-up without recursion: children come after their parent in the flat tree.
json tree_to_json(const evaluation::Sequence& seq, const std::vector<json>& steps,
                  const SequenceRequest& resolved) {
  const auto& g = *resolved.grammar;
  std::vector<json> nodes(seq.tree.size());
  for (std::size_t i = seq.tree.size(); i-- > 0;) {
    const auto& n = seq.tree[i];
    json node = {
        {"symbol", g.symbol_name(n.symbol)},
        {"kind", n.terminal ? "terminal" : "nonterminal"},
        {"p", n.p},
        {"attributes",
         {{"in", attributes_to_json(n.in, resolved)}, {"out", attributes_to_json(n.out, resolved)}}}};
    if (n.rule) {
      node["rule"] = *n.rule;
      node["alternative"] = g.rule(*n.rule).alternative;
    }
    // User attributes (docs/attributes.md): their values when the node was done.
    if (const auto* program = g.attributes(); program && !n.values.empty()) {
      json values = json::object();
      const auto declared = program->attributes_of(n.symbol);
      for (std::size_t k = 0; k < declared.size() && k < n.values.size(); ++k) {
        const auto& v = n.values[k];
        values[declared[k].name] = v.type == grammar::ValueType::integer ? json(v.i)
                                   : v.type == grammar::ValueType::real  ? json(v.r)
                                                                         : json(v.b);
      }
      node["attributes"]["values"] = std::move(values);
    }
    if (n.terminal && n.step >= 0) {
      const auto& step = steps[static_cast<std::size_t>(n.step)];
      node["step"] = n.step;
      node["primitive"] = step["primitive"];
      node["keywords"] = g.terminal(n.symbol).keywords;
      node["consumed"] = step["consumed"];
      node["start"] = step["start"];
      node["end"] = step["end"];
    }
    json children = json::array();
    for (auto c : n.children) children.push_back(std::move(nodes[c]));
    node["children"] = std::move(children);
    nodes[i] = std::move(node);
  }
  return nodes.empty() ? json(nullptr) : std::move(nodes[0]);
}

const char* assertion_name(evaluation::Failure::Assertion a) {
  using A = evaluation::Failure::Assertion;
  switch (a) {
    case A::reachable_target:
      return "reachable_target";
    case A::target_present:
      return "target_present";
    case A::condition:
      return "condition";
    case A::reachable_transition:
      return "reachable_transition";
    case A::viapoints_empty:
      return "viapoints_empty";
    case A::max_depth:
      return "max_depth";
    case A::attribute_condition:
      return "attribute_condition";
  }
  return "unknown";
}

json failure_to_json(const evaluation::Failure& f, const SequenceRequest& resolved) {
  json out = {{"assert", assertion_name(f.assertion)},
              {"message", f.message},
              {"symbol_path", f.symbol_path},
              {"count", f.count},
              {"progress", f.progress}};
  if (!f.terminal.empty()) out["terminal"] = f.terminal;
  if (!f.primitive.empty()) {
    out["primitive"] = f.primitive;
    out["distance"] = std::isfinite(f.distance) ? json(f.distance) : json(nullptr);
    out["phase"] = f.phase;
    if (f.dimension >= 0 && static_cast<std::size_t>(f.dimension) < resolved.library->dims.size())
      out["dimension"] = resolved.library->dims[static_cast<std::size_t>(f.dimension)];
  }
  if (!f.primitives.empty()) out["primitives"] = f.primitives;
  if (!f.keyword.empty()) out["keyword"] = f.keyword;
  if (!f.label.empty()) out["label"] = f.label;
  if (f.index >= 0) out["index"] = f.index;
  if (f.point.size() > 0) out["point"] = partial_point_to_json(f.point, resolved.library->dims);
  if (!f.after.empty()) out["after"] = f.after;
  return out;
}

json reference_result(const evaluation::Result& result, const SequenceRequest& resolved) {
  json sequences = json::array();
  for (const auto& seq : result.sequences) {
    std::vector<json> steps;
    steps.reserve(seq.steps.size());
    for (const auto& s : seq.steps) steps.push_back(step_to_json(s, resolved));
    json terminals = json::array();
    for (auto t : seq.terminals) terminals.push_back(resolved.grammar->symbol_name(t));
    json tree = tree_to_json(seq, steps, resolved);
    sequences.push_back({{"terminals", std::move(terminals)},
                         {"probability", seq.probability},
                         {"steps", std::move(steps)},
                         {"tree", std::move(tree)}});
  }
  json stats = {{"evaluations", result.stats.evaluations},
                {"backtracks", result.stats.backtracks},
                {"conditionings", result.stats.conditionings},
                {"derivations", result.stats.derivations},
                {"deepest", result.stats.deepest}};
  if (resolved.report_elapsed) stats["elapsed_ms"] = result.stats.elapsed_ms;
  json out = {{"status", evaluation::to_string(result.status)},
              {"seed", resolved.request.seed},
              {"sequences", std::move(sequences)},
              {"stats", std::move(stats)}};
  if (result.status != evaluation::Status::solved) {
    out["reason"] = result.reason;
    json failures = json::array();
    for (const auto& f : result.failures) failures.push_back(failure_to_json(f, resolved));
    out["failures"] = std::move(failures);
  }
  if (result.status == evaluation::Status::budget_exhausted)
    out["bound"] = evaluation::to_string(result.bound);
  if (resolved.request.mode == evaluation::Mode::sample) out["draws"] = result.draws_completed;
  return out;
}

// ---- Comparisons.

// The same value: the same types (a non-negative integer may be signed in one and unsigned in the
// other: the parser reads every non-negative integer as unsigned), doubles bit for bit, object
// members by name. Iterative: the trees are 100 000 levels deep.
::testing::AssertionResult same_value(const json& got, const json& want) {
  struct Pair {
    const json* got;
    const json* want;
    std::string where;
  };
  std::vector<Pair> todo{{&got, &want, ""}};
  while (!todo.empty()) {
    const Pair p = std::move(todo.back());
    todo.pop_back();
    const json& a = *p.got;
    const json& b = *p.want;
    const auto shown = [](const json& v) {
      return v.dump(-1, ' ', false, json::error_handler_t::replace).substr(0, 200);
    };
    auto differ = [&](const char* what) {
      return ::testing::AssertionFailure() << (p.where.empty() ? "/" : p.where) << ": " << what << ", got "
                                           << a.type_name() << " " << shown(a) << ", want "
                                           << b.type_name() << " " << shown(b);
    };
    const auto below = [&](const std::string& key) {
      return p.where.size() < 300 ? p.where + "/" + key : p.where;  // deep paths stay short
    };
    if (a.is_number_integer() && b.is_number_integer()) {
      if (a.dump() != b.dump()) return differ("different integers");
    } else if (a.is_number_float() && b.is_number_float()) {
      if (std::bit_cast<std::uint64_t>(a.get<double>()) != std::bit_cast<std::uint64_t>(b.get<double>()))
        return differ("different doubles");
    } else if (a.type() != b.type()) {
      return differ("different types");
    } else if (a.is_array()) {
      if (a.size() != b.size()) return differ("different lengths");
      for (std::size_t i = 0; i < a.size(); ++i) todo.push_back({&a[i], &b[i], below(std::to_string(i))});
    } else if (a.is_object()) {
      if (a.size() != b.size()) return differ("different members");
      for (auto i = a.begin(), j = b.begin(); i != a.end(); ++i, ++j) {
        if (i.key() != j.key()) return differ(("member '" + i.key() + "' vs '" + j.key() + "'").c_str());
        todo.push_back({&i.value(), &j.value(), below(i.key())});
      }
    } else if (a != b) {
      return differ("different values");
    }
  }
  return ::testing::AssertionSuccess();
}

// Every object of the text has its members in strictly increasing byte order, as the std::map of a
// nlohmann::json has them (and so the text the tree gave): a stable text, not only a stable value.
// Read with SAX: no tree, so 100 000 levels cost nothing.
class MemberOrder : public nlohmann::json_sax<json> {
 public:
  std::string problem;

  bool start_object(std::size_t) override {
    last_.emplace_back();
    return true;
  }
  bool key(string_t& k) override {
    auto& last = last_.back();
    if (last && !(*last < k)) {
      problem = "'" + k + "' after '" + *last + "'";
      return false;
    }
    last = k;
    return true;
  }
  bool end_object() override {
    last_.pop_back();
    return true;
  }
  bool parse_error(std::size_t at, const std::string&, const nlohmann::detail::exception& e) override {
    problem = "not JSON at " + std::to_string(at) + ": " + e.what();
    return false;
  }
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }

 private:
  std::vector<std::optional<std::string>> last_;  // per open object, its last member's name
};

::testing::AssertionResult members_sorted(const std::string& text) {
  MemberOrder order;
  if (json::sax_parse(text, &order) && order.problem.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << order.problem;
}

struct Evaluated {
  SequenceRequest resolved;
  evaluation::Result result;
};

Evaluated evaluate_body(const json& body) {
  auto resolved = sequence_request_from_json(body, Context{});
  EXPECT_TRUE(resolved.has_value()) << (resolved ? "" : resolved.error().message);
  if (!resolved) return {};
  auto result = evaluation::evaluate(*resolved->grammar, *resolved->library, resolved->request);
  EXPECT_TRUE(result.has_value()) << (result ? "" : result.error().message);
  if (!result) return {};
  return {std::move(resolved).value(), std::move(result).value()};
}

// What a client reads from the reference tree's text (NaN and inf as null, invalid UTF-8
// replaced), read back. grisu2's text reads back as the tree's doubles, bit for bit.
json received_before(const Evaluated& e) {
  return json::parse(json_text(reference_result(e.result, e.resolved)));
}

// The text against the reference, and its member order.
void expect_reference_value(const Evaluated& e) {
  const std::string text = sequence_result_text(e.result, e.resolved);
  EXPECT_TRUE(same_value(json::parse(text), received_before(e)));
  EXPECT_TRUE(members_sorted(text));
}

json scene_request(double stone_x, double stone_y, double field_x, double field_y) {
  return {{"grammar", std::string(testing::kPickAndPlaceGrammar)},
          {"library", library_to_json(*testing::pick_and_place_library())},
          {"transition", {{"x", 0.30}, {"y", 0.0}, {"z", 0.30}, {"gripper", 1.0}}},
          {"targets",
           {{"stone", {{{"point", {{"x", stone_x}, {"y", stone_y}, {"z", 0.02}}}, {"label", "4"}}}},
            {"field", {{{"point", {{"x", field_x}, {"y", field_y}, {"z", 0.02}}}, {"label", "7"}}}}}},
          {"mode", "sample"},
          {"n", 4},
          {"seed", 7},
          {"options", {{"trajectory_samples", 50}}}};
}

// ---- Real evaluation results.

TEST(SequenceResultText, SampleWithTrajectoriesIsTheTreesValue) {
  const Evaluated e = evaluate_body(scene_request(0.72, 0.30, 0.50, -0.30));
  ASSERT_EQ(e.result.status, evaluation::Status::solved);
  ASSERT_EQ(e.result.sequences.size(), 4u);
  ASSERT_EQ(e.result.sequences[0].steps[0].trajectory.phase.size(), 50u);
  expect_reference_value(e);
}

// A server's shared cache of trajectory arrays: the same text as without it, written again from it,
// and never another library's text for the same numbers under other dimension names.
TEST(SequenceResultText, TheSharedTrajectoryCacheChangesNoText) {
  const Evaluated e = evaluate_body(scene_request(0.72, 0.30, 0.50, -0.30));
  ASSERT_EQ(e.result.status, evaluation::Status::solved);
  Evaluated renamed = e;
  auto library = std::make_shared<primitives::Library>(*e.resolved.library);
  library->dims[0] = "renamed_" + library->dims[0];
  renamed.resolved.library = library;

  ArrayTextCache cache(1 << 20);
  const std::string plain = sequence_result_text(e.result, e.resolved);
  const std::string plain_renamed = sequence_result_text(renamed.result, renamed.resolved);
  ASSERT_NE(plain, plain_renamed);
  EXPECT_EQ(sequence_result_text(e.result, e.resolved, &cache), plain);
  const auto first = cache.stats();
  EXPECT_GT(first.misses, 0u);
  EXPECT_EQ(sequence_result_text(e.result, e.resolved, &cache), plain);
  // Every array from the cache the second time (some already the first: sequences share steps).
  EXPECT_EQ(cache.stats().hits, first.hits + (first.hits + first.misses));
  EXPECT_EQ(cache.stats().misses, first.misses);
  EXPECT_EQ(sequence_result_text(renamed.result, renamed.resolved, &cache), plain_renamed);
  EXPECT_EQ(sequence_result_text(renamed.result, renamed.resolved, &cache), plain_renamed);
}

TEST(SequenceResultText, TopKAndMostProbableAreTheTreesValue) {
  json body = scene_request(0.70, 0.30, 0.50, -0.15);
  body["mode"] = "top_k";
  body["k"] = 3;
  body["options"]["report_elapsed"] = false;
  expect_reference_value(evaluate_body(body));
  body["mode"] = "most_probable";
  body["options"]["trajectory_samples"] = 0;  // steps without "trajectory"
  const Evaluated e = evaluate_body(body);
  ASSERT_EQ(e.result.status, evaluation::Status::solved);
  EXPECT_TRUE(e.result.sequences[0].steps[0].trajectory.phase.empty());
  expect_reference_value(e);
}

TEST(SequenceResultText, UnsolvableFailuresAreTheTreesValue) {
  const Evaluated e = evaluate_body(scene_request(0.70, 0.55, 0.50, -0.30));
  ASSERT_EQ(e.result.status, evaluation::Status::unsolvable);
  ASSERT_FALSE(e.result.failures.empty());
  expect_reference_value(e);
}

TEST(SequenceResultText, BudgetExhaustedIsTheTreesValue) {
  json body = scene_request(0.72, 0.30, 0.50, -0.30);
  body["options"]["max_evaluations"] = 3;
  const Evaluated e = evaluate_body(body);
  ASSERT_EQ(e.result.status, evaluation::Status::budget_exhausted);
  expect_reference_value(e);
}

TEST(SequenceResultText, ViapointsAndUserAttributesAreTheTreesValue) {
  const std::string loop = testing::pick_and_place_loop_grammar(
      "@attribute START synthesized real scale\n@attribute START synthesized bool ok\n",
      "  START.scale = 0.5\n  START.ok = true\n");
  json body = scene_request(0.72, 0.30, 0.50, -0.30);
  body["grammar"] = loop;
  body["targets"]["stone"].push_back({{"point", {{"x", 0.42}, {"y", 0.27}, {"z", 0.02}}}});
  body["targets"]["field"].push_back({{"point", {{"x", 0.50}, {"y", -0.18}, {"z", 0.02}}}});
  body["mode"] = "most_probable";
  const Evaluated e = evaluate_body(body);
  ASSERT_EQ(e.result.status, evaluation::Status::solved);
  ASSERT_FALSE(e.result.sequences[0].tree[0].values.empty());
  expect_reference_value(e);

  // A via-point: consumed as kind "viapoint", or a viapoints_empty failure; either way the same value.
  body = scene_request(0.72, 0.30, 0.50, -0.30);
  body["viapoints"] = {{{"x", 0.30}, {"y", 0.0}, {"z", 0.30}}};
  expect_reference_value(evaluate_body(body));
}

// ---- Hand-made edge cases on a real result: values the engine rarely gives.

TEST(SequenceResultText, EdgeCasesAreTheTreesValue) {
  Evaluated e = evaluate_body(scene_request(0.72, 0.30, 0.50, -0.30));
  ASSERT_EQ(e.result.status, evaluation::Status::solved);
  // Dimension names out of order, repeated (the last one wins, as object[name] = v did), not ASCII.
  auto library = std::make_shared<primitives::Library>(*e.resolved.library);
  library->dims = {"z", "a\"quoted\"", "z", "\xc3\xa9t\xc3\xa9"};
  e.resolved.library = library;
  e.resolved.request.targets.push_back({"field", {}});  // a repeated target key
  auto& seq = e.result.sequences[0];
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  seq.probability = 1e-310;  // subnormal
  seq.steps[0].start[0] = nan;
  seq.steps[0].end[1] = -inf;
  seq.steps[0].end[2] = -0.0;
  seq.steps[0].trajectory.mean(3, 1) = inf;
  seq.steps[0].trajectory.std(0, 0) = 1e308;
  seq.steps[0].trajectory.std(1, 0) = 3.0;  // an integer as a double: stays a double
  seq.steps[1].start.conservativeResize(2);  // fewer values than dimensions
  // Phases are written once and repeated while the steps share them: a step whose phases differ by
  // one bit, then one with fewer, must get its own.
  ASSERT_GE(seq.steps.size(), 3u);
  ASSERT_FALSE(seq.steps[1].trajectory.phase.empty());
  seq.steps[1].trajectory.phase[1] = std::nextafter(seq.steps[1].trajectory.phase[1], 1.0);
  seq.steps[2].trajectory.phase.pop_back();
  ASSERT_FALSE(seq.steps[0].consumed.empty());
  auto& c = seq.steps[0].consumed[0];
  c.label = "tab\there \xff\xfe bad UTF-8, \x01 control";
  c.distance = inf;
  c.point.dims.push_back(7);  // a dimension the library lacks: left out
  c.point.values.conservativeResize(c.point.values.size() + 1);
  c.point.values[c.point.values.size() - 1] = 1.0;
  seq.tree[0].in.targets_left.push_back(9);  // three counts for three keys, one repeated
  seq.tree[0].out.targets_left.pop_back();   // fewer counts than keys
  seq.tree[0].children.push_back(0);         // not after its parent: null, as the tree builder left it
  evaluation::Failure f;
  f.assertion = evaluation::Failure::Assertion::condition;
  f.symbol_path = {"START", "MOVE"};
  f.terminal = "pick_far";
  f.primitive = "pick_far";
  f.primitives = {"pick_far", "pick_near"};
  f.distance = nan;
  f.dimension = 2;
  f.keyword = "stone";
  f.label = "\xe2\x86\x92 \\ \"";
  f.index = 0;
  f.point = c.point;
  f.after = "home";
  f.count = std::numeric_limits<std::uint64_t>::max();
  f.message = "a sentence\nwith a newline";
  e.result.failures = {f, evaluation::Failure{}};
  e.result.status = evaluation::Status::budget_exhausted;
  e.result.bound = evaluation::Bound::deadline;
  e.result.reason = "r\xc3";
  e.result.stats.elapsed_ms = 0.1 + 0.2;
  expect_reference_value(e);
}

// ---- Depth: the writer keeps a constant stack.

// A real result whose first parse tree is a chain of `levels` nodes (START's copies, a terminal last).
Evaluated chain(std::uint32_t levels) {
  Evaluated e = evaluate_body(scene_request(0.72, 0.30, 0.50, -0.30));
  auto& tree = e.result.sequences.at(0).tree;
  const evaluation::TreeNode root = tree.at(0), leaf = tree.at(2);  // START, and MOVE's first child
  EXPECT_TRUE(leaf.terminal);
  tree.assign(levels, root);
  for (std::uint32_t i = 0; i + 1 < levels; ++i) tree[i].children = {i + 1};
  tree.back() = leaf;
  tree.back().children.clear();
  return e;
}

TEST(SequenceResultText, DeepTreeIsTheTreesValue) {
  const Evaluated e = chain(api::limits::kMaxSequenceDepth);
  expect_reference_value(e);
}

TEST(SequenceResultText, AHundredThousandLevelTreeNeedsNoStack) {
  constexpr std::uint32_t kLevels = 100000;
  const Evaluated e = chain(kLevels);
  // In a thread with 256 KiB of stack: a writer recursing per level would need megabytes.
  struct Work {
    const Evaluated* e;
    std::string text;
  } work{&e, {}};
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstacksize(&attr, 256 * 1024);
  pthread_t thread;
  ASSERT_EQ(pthread_create(
                &thread, &attr,
                [](void* p) -> void* {
                  auto* j = static_cast<Work*>(p);
                  j->text = sequence_result_text(j->e->result, j->e->resolved);
                  return nullptr;
                },
                &work),
            0);
  pthread_join(thread, nullptr);
  pthread_attr_destroy(&attr);
  // Every level opened and closed (the value itself is compared at 10 000 levels above): the first
  // sequence's tree, up to the second's, opens a child kLevels - 1 times.
  const std::size_t first = work.text.find("\"tree\":"), second = work.text.find("\"tree\":", first + 1);
  ASSERT_NE(first, std::string::npos);
  const std::string tree = work.text.substr(first, second == std::string::npos ? second : second - first);
  std::size_t opened = 0;
  for (std::size_t at = 0; (at = tree.find("\"children\":[{", at)) != std::string::npos; ++at) ++opened;
  EXPECT_EQ(opened, kLevels - 1);
  EXPECT_TRUE(members_sorted(work.text));
}

// ---- The writer's parts.

std::string number_text(double d) {
  std::string s;
  append_json_number(s, d);
  return s;
}

TEST(JsonWriter, DoublesReadBackBitForBitAndStayDoubles) {
  std::vector<double> values = {0.0,
                                -0.0,
                                1.0,
                                -1.0,
                                3.0,
                                0.1,
                                0.1 + 0.2,
                                1e308,
                                -1e308,
                                1e-308,
                                5e-324,
                                2.2250738585072014e-308,
                                2.2250738585072009e-308,
                                std::numeric_limits<double>::max(),
                                std::numeric_limits<double>::lowest(),
                                std::numeric_limits<double>::epsilon(),
                                9007199254740992.0,
                                9007199254740993.0,
                                1e15,
                                1e16,
                                1e21,
                                1e22,
                                123456789012345680000.0,
                                1e-5,
                                1e-7,
                                0.5,
                                1.0 / 3};
  Random rng(11);
  for (int i = 0; i < 20000; ++i) {
    const double d = std::bit_cast<double>(rng.next_u64());  // every exponent, subnormals included
    if (std::isfinite(d)) values.push_back(d);
  }
  for (int i = 0; i < 2000; ++i) values.push_back(std::floor(rng.normal() * 1e6));  // integers as doubles
  for (const double d : values) {
    const std::string text = number_text(d);
    // An independent reader (strtod), and nlohmann's: the same bits, and a floating-point number.
    EXPECT_EQ(std::bit_cast<std::uint64_t>(std::strtod(text.c_str(), nullptr)), std::bit_cast<std::uint64_t>(d))
        << text;
    const json back = json::parse(text);
    ASSERT_TRUE(back.is_number_float()) << text;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back.get<double>()), std::bit_cast<std::uint64_t>(d)) << text;
    EXPECT_LE(text.size(), json(d).dump().size()) << text << " vs " << json(d).dump();
  }
  EXPECT_EQ(number_text(1.0), "1.0");
  EXPECT_EQ(number_text(-0.0), "-0.0");
  EXPECT_EQ(number_text(3.0), json(3.0).dump());
  EXPECT_EQ(number_text(0.1), "0.1");
  EXPECT_EQ(number_text(1e308), "1e+308");
  EXPECT_EQ(number_text(5e-324), "5e-324");
}

TEST(JsonWriter, NonFiniteDoublesAreNullAsInDump) {
  for (const double d : {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_EQ(number_text(d), "null");
    EXPECT_EQ(number_text(d), json(d).dump());
  }
}

TEST(JsonWriter, StringsAreDumpsText) {
  std::vector<std::string> strings = {"",
                                      "plain",
                                      "quote \" backslash \\ slash /",
                                      "\b\f\n\r\t \x01 \x1f \x7f",
                                      "\xc3\xa9 \xe2\x86\x92 \xf0\x9f\x98\x80",
                                      "bad \xff \xc3\x28 \xe2\x82 \xf0\x9f\x98",
                                      std::string("nul \0 inside", 12)};
  Random rng(5);
  for (int i = 0; i < 2000; ++i) {
    std::string s(rng.below(12), ' ');
    for (char& ch : s) ch = static_cast<char>(rng.below(256));
    strings.push_back(s);
  }
  for (const auto& s : strings) {
    std::string text;
    append_json_string(text, s);
    EXPECT_EQ(text, json(s).dump(-1, ' ', false, json::error_handler_t::replace));
  }
}

TEST(JsonWriter, NestsWithCommasWhereTheyBelong) {
  JsonWriter w;
  w.begin_object();
  w.key("a");
  w.value(1);
  w.key("b");
  w.begin_array();
  w.value(true);
  w.null();
  w.value("x");
  w.begin_array();
  w.end_array();
  w.value(std::numeric_limits<std::int64_t>::min());
  w.value(std::numeric_limits<std::uint64_t>::max());
  w.end_array();
  w.key("c");
  w.begin_object();
  w.end_object();
  w.key("d");
  w.raw("[1,2]");
  w.key("e");
  w.value(2.5);
  w.end_object();
  EXPECT_EQ(w.text(), R"({"a":1,"b":[true,null,"x",[],-9223372036854775808,18446744073709551615],"c":{},"d":[1,2],"e":2.5})");
}

}  // namespace
}  // namespace mpseq::api
