#include "api/sequence_result_text.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "api/array_text_cache.hpp"
#include "engine/grammar/attribute_program.hpp"
#include "engine/primitives/dmp.hpp"
#include "engine/primitives/promp.hpp"

namespace mpseq::api {

namespace {

// Member names appear in the order nlohmann's std::map held them: sorted bytewise. Fixed members
// are written in that order by hand (alphabetical in the code below); names that come from data
// (dimensions, target keys, attributes) are sorted here. A repeated name is written once, with the
// value of its last occurrence, as `object[name] = value` left it.
template <class KeyOf>
void map_order(std::size_t n, KeyOf key_of, std::vector<std::size_t>& order) {
  order.resize(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return std::string_view(key_of(a)) < key_of(b); });
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool last_of_run = i + 1 == n || std::string_view(key_of(order[i])) != key_of(order[i + 1]);
    if (last_of_run) order[kept++] = order[i];
  }
  order.resize(kept);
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

class ResultWriter {
 public:
  ResultWriter(JsonWriter& w, const SequenceRequest& resolved, ArrayTextCache* cache)
      : w_(w), resolved_(resolved), g_(*resolved.grammar), dims_(resolved.library->dims), cache_(cache) {
    map_order(dims_.size(), [&](std::size_t i) -> const std::string& { return dims_[i]; }, dim_order_);
    map_order(
        resolved.request.targets.size(),
        [&](std::size_t i) -> const std::string& { return resolved_.request.targets[i].key; }, target_order_);
  }

  void result(const evaluation::Result& r) {
    w_.begin_object();
    if (r.status == evaluation::Status::budget_exhausted) {
      w_.key("bound");
      w_.value(evaluation::to_string(r.bound));
    }
    if (resolved_.request.mode == evaluation::Mode::sample) {
      w_.key("draws");
      w_.value(r.draws_completed);
    }
    const bool solved = r.status == evaluation::Status::solved;
    if (!solved) {
      w_.key("failures");
      w_.begin_array();
      for (const auto& f : r.failures) failure(f);
      w_.end_array();
      w_.key("reason");
      w_.value(r.reason);
    }
    w_.key("seed");
    w_.value(resolved_.request.seed);
    w_.key("sequences");
    w_.begin_array();
    for (const auto& seq : r.sequences) sequence(seq);
    w_.end_array();
    w_.key("stats");
    stats(r.stats);
    w_.key("status");
    w_.value(evaluation::to_string(r.status));
    w_.end_object();
  }

 private:
  // A full state: every dimension the library names (as many as the state has).
  void full_point(const Eigen::VectorXd& state) {
    w_.begin_object();
    for (const std::size_t i : first_dims(std::min(dims_.size(), static_cast<std::size_t>(state.size())))) {
      w_.key(dims_[i]);
      w_.value(state[static_cast<Eigen::Index>(i)]);
    }
    w_.end_object();
  }

  // A point given in some dimensions; indices the library does not have are left out.
  void partial_point(const primitives::Point& p) {
    given_.clear();
    for (std::size_t i = 0; i < p.dims.size(); ++i)
      if (static_cast<std::size_t>(p.dims[i]) < dims_.size()) given_.push_back(i);
    map_order(
        given_.size(),
        [&](std::size_t k) -> const std::string& { return dims_[static_cast<std::size_t>(p.dims[given_[k]])]; },
        scratch_);
    w_.begin_object();
    for (const std::size_t k : scratch_) {
      const std::size_t i = given_[k];
      w_.key(dims_[static_cast<std::size_t>(p.dims[i])]);
      w_.value(p.values[static_cast<Eigen::Index>(i)]);
    }
    w_.end_object();
  }

  // A tree has two summaries a node, and consecutive ones share their transition (one immutable
  // point, held by the result for as long as this writer lives): its text is written once an answer.
  void transition(const std::shared_ptr<const primitives::Point>& p) {
    if (const auto it = transition_text_.find(p.get()); it != transition_text_.end()) {
      w_.raw(it->second);
      return;
    }
    const std::size_t start = w_.text().size();  // after a key: the object's '{' comes next
    partial_point(*p);
    transition_text_.emplace(p.get(), w_.text().substr(start));
  }

  void doubles(const double* v, std::size_t n) { w_.numbers(v, n); }

  // Every step of a sequence samples its trajectory at the same phases: their text is written once
  // an answer (from the shared cache when there is one: every answer has the same phases) and
  // repeated, a tenth of a response's numbers.
  void phases(const std::vector<double>& phase) {
    const bool same = phase.size() == last_phase_.size() &&
                      std::equal(phase.begin(), phase.end(), last_phase_.begin(),
                                 [](double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); });
    if (!same) {
      last_phase_text_.clear();
      if (cache_)
        cache_->append(last_phase_text_, phase.data(), phase.size());
      else
        append_json_numbers(last_phase_text_, phase.data(), phase.size());
      last_phase_ = phase;
    }
    w_.raw(last_phase_text_);
  }

  void strings(const std::vector<std::string>& list) {
    w_.begin_array();
    for (const auto& s : list) w_.value(s);
    w_.end_array();
  }

  // The first n dimensions, in name order.
  const std::vector<std::size_t>& first_dims(std::size_t n) {
    if (n == dims_.size()) return dim_order_;
    map_order(n, [&](std::size_t i) -> const std::string& { return dims_[i]; }, scratch_);
    return scratch_;
  }

  // Per dimension, the matrix's column (phases × dims) as an array.
  void columns(const Eigen::MatrixXd& m) {
    w_.begin_object();
    for (const std::size_t i : first_dims(std::min(dims_.size(), static_cast<std::size_t>(m.cols())))) {
      w_.key(dims_[i]);
      const double* column = m.data() + static_cast<Eigen::Index>(i) * m.rows();
      if (cache_)
        w_.numbers(column, static_cast<std::size_t>(m.rows()), *cache_);  // trajectories recur across answers
      else
        doubles(column, static_cast<std::size_t>(m.rows()));
    }
    w_.end_object();
  }

  void trajectory(const primitives::Trajectory& t) {
    w_.begin_object();
    w_.key("mean");
    columns(t.mean);
    w_.key("phase");
    phases(t.phase);
    if (resolved_.trajectory_std) {
      w_.key("std");
      columns(t.std);
    }
    if (!resolved_.trajectory_time.empty()) {
      w_.key("time");
      w_.numbers(resolved_.trajectory_time.data(), resolved_.trajectory_time.size());
    }
    w_.end_object();
  }

  // A vector of numbers; conditioned weights recur across answers as trajectories do.
  void vector(const Eigen::VectorXd& v) {
    if (cache_)
      w_.numbers(v.data(), static_cast<std::size_t>(v.size()), *cache_);
    else
      doubles(v.data(), static_cast<std::size_t>(v.size()));
  }

  // A symmetric matrix as its rows (a column of a symmetric matrix is its row).
  void symmetric(const Eigen::MatrixXd& m) {
    w_.begin_array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) vector(m.col(c));
    w_.end_array();
  }

  void region(const primitives::Gaussian& g, bool covariance) {
    w_.begin_object();
    if (covariance) {
      w_.key("cov");
      symmetric(g.cov);
    }
    w_.key("mean");
    vector(g.mean);
    w_.end_object();
  }

  // The primitive as the evaluation conditioned it, in the library's convention (dimension-major
  // weights): the numbers POST …/condition answers for the same points.
  void weights(const primitives::Primitive& p) {
    const bool covariance = resolved_.parts.has(AnswerPart::covariance);
    w_.begin_object();
    if (const auto* promp = dynamic_cast<const primitives::ProMP*>(&p)) {
      if (covariance) {
        w_.key("cov");
        symmetric(promp->cov());
      }
      w_.key("mean");
      vector(promp->mean());
      w_.key("type");
      w_.value("promp");
    } else if (const auto* dmp = dynamic_cast<const primitives::DMP*>(&p)) {
      w_.key("goal");
      region(dmp->goal(), covariance);
      w_.key("start");
      region(dmp->start(), covariance);
      w_.key("type");
      w_.value("dmp");
      w_.key("weights");
      vector(dmp->weights());
    } else {
      w_.key("type");
      w_.value(p.type());
    }
    w_.end_object();
  }

  void consumed(const evaluation::Consumed& c) {
    const bool target = c.kind == evaluation::Consumed::Kind::target;
    w_.begin_object();
    w_.key("distance");
    w_.value(c.distance);
    w_.key("index");
    w_.value(c.index);
    if (target) {
      w_.key("keyword");
      w_.value(c.keyword);
    }
    w_.key("kind");
    w_.value(target ? "target" : "viapoint");
    if (!c.label.empty()) {
      w_.key("label");
      w_.value(c.label);
    }
    w_.key("phase");
    w_.value(c.phase);
    w_.key("point");
    partial_point(c.point);
    w_.end_object();
  }

  void consumed_list(const evaluation::Step& step) {
    w_.begin_array();
    for (const auto& c : step.consumed) consumed(c);
    w_.end_array();
  }

  void step(const evaluation::Step& s) {
    const bool whole = resolved_.parts.has(AnswerPart::steps);
    w_.begin_object();
    if (whole) {
      w_.key("consumed");
      consumed_list(s);
      w_.key("end");
      full_point(s.end);
    }
    w_.key("primitive");
    w_.value(s.primitive);
    if (whole) {
      w_.key("start");
      full_point(s.start);
    }
    w_.key("terminal");
    w_.value(g_.symbol_name(s.terminal));
    if (resolved_.parts.has(AnswerPart::trajectory) && !s.trajectory.phase.empty()) {
      w_.key("trajectory");
      trajectory(s.trajectory);
    }
    if ((resolved_.parts.has(AnswerPart::weights) || resolved_.parts.has(AnswerPart::covariance)) &&
        s.conditioned) {
      w_.key("weights");
      weights(*s.conditioned);
    }
    w_.end_object();
  }

  void attributes(const evaluation::AttributeSummary& s) {
    w_.begin_object();
    w_.key("targets");
    const std::size_t n = std::min(s.targets_left.size(), resolved_.request.targets.size());
    const std::vector<std::size_t>* order = &target_order_;
    if (n != resolved_.request.targets.size()) {
      map_order(
          n, [&](std::size_t i) -> const std::string& { return resolved_.request.targets[i].key; }, scratch_);
      order = &scratch_;
    }
    w_.begin_object();
    for (const std::size_t i : *order) {
      w_.key(resolved_.request.targets[i].key);
      w_.value(s.targets_left[i]);
    }
    w_.end_object();
    w_.key("transition");
    transition(s.transition);
    w_.key("viapoints");
    w_.value(s.viapoints_left);
    w_.end_object();
  }

  // User attributes (docs/attributes.md): their values when the node was done.
  void values(const evaluation::TreeNode& n) {
    const auto declared = g_.attributes()->attributes_of(n.symbol);
    map_order(
        std::min(declared.size(), n.values.size()),
        [&](std::size_t k) -> const std::string& { return declared[k].name; }, scratch_);
    w_.begin_object();
    for (const std::size_t k : scratch_) {
      const auto& v = n.values[k];
      w_.key(declared[k].name);
      if (v.type == grammar::ValueType::integer)
        w_.value(v.i);
      else if (v.type == grammar::ValueType::real)
        w_.value(v.r);
      else
        w_.value(v.b);
    }
    w_.end_object();
  }

  // The step a terminal node ran, if any.
  const evaluation::Step* step_of(const evaluation::Sequence& seq, const evaluation::TreeNode& n) const {
    if (!n.terminal || n.step < 0 || static_cast<std::size_t>(n.step) >= seq.steps.size()) return nullptr;
    return &seq.steps[static_cast<std::size_t>(n.step)];
  }

  // A node up to the opening of its children (members before "children" in name order).
  void node_head(const evaluation::TreeNode& n) {
    w_.begin_object();
    if (n.rule) {
      w_.key("alternative");
      w_.value(g_.rule(*n.rule).alternative);
    }
    w_.key("attributes");
    w_.begin_object();
    w_.key("in");
    attributes(n.in);
    w_.key("out");
    attributes(n.out);
    if (g_.attributes() && !n.values.empty()) {
      w_.key("values");
      values(n);
    }
    w_.end_object();
    w_.key("children");
    w_.begin_array();
  }

  // The rest of a node, after its children.
  void node_tail(const evaluation::Sequence& seq, const evaluation::TreeNode& n) {
    w_.end_array();
    const evaluation::Step* s = step_of(seq, n);
    if (s) {
      w_.key("consumed");
      consumed_list(*s);
      w_.key("end");
      full_point(s->end);
      w_.key("keywords");
      strings(g_.terminal(n.symbol).keywords);
    }
    w_.key("kind");
    w_.value(n.terminal ? "terminal" : "nonterminal");
    w_.key("p");
    w_.value(n.p);
    if (s) {
      w_.key("primitive");
      w_.value(s->primitive);
    }
    if (n.rule) {
      w_.key("rule");
      w_.value(*n.rule);
    }
    if (s) {
      w_.key("start");
      full_point(s->start);
      w_.key("step");
      w_.value(n.step);
    }
    w_.key("symbol");
    w_.value(g_.symbol_name(n.symbol));
    w_.end_object();
  }

  // Depth first with an explicit stack: trees are as deep as the derivation (10 000+ levels).
  // Children come after their parent (pre-order); an index that does not is written as null, which
  // is what a nlohmann::json tree builder leaves there, and keeps a malformed tree finite.
  void tree(const evaluation::Sequence& seq) {
    if (seq.tree.empty()) {
      w_.null();
      return;
    }
    struct Frame {
      std::uint32_t node;
      std::size_t next_child;
    };
    std::vector<Frame> stack;
    stack.push_back({0, 0});
    node_head(seq.tree[0]);
    while (!stack.empty()) {
      Frame& top = stack.back();
      const auto& n = seq.tree[top.node];
      if (top.next_child == n.children.size()) {
        node_tail(seq, n);
        stack.pop_back();
        continue;
      }
      const std::uint32_t c = n.children[top.next_child++];
      if (c <= top.node || c >= seq.tree.size()) {
        w_.null();
        continue;
      }
      stack.push_back({c, 0});  // `top` and `n` are not used after this
      node_head(seq.tree[c]);
    }
  }

  void sequence(const evaluation::Sequence& seq) {
    w_.begin_object();
    w_.key("probability");
    w_.value(seq.probability);
    if (resolved_.parts.any_step_part()) {
      w_.key("steps");
      w_.begin_array();
      for (const auto& s : seq.steps) step(s);
      w_.end_array();
    }
    if (resolved_.parts.has(AnswerPart::terminals)) {
      w_.key("terminals");
      w_.begin_array();
      for (const auto t : seq.terminals) w_.value(g_.symbol_name(t));
      w_.end_array();
    }
    if (resolved_.parts.has(AnswerPart::tree)) {
      w_.key("tree");
      tree(seq);
    }
    w_.end_object();
  }

  void failure(const evaluation::Failure& f) {
    const bool closest = !f.primitive.empty();
    w_.begin_object();
    if (!f.after.empty()) {
      w_.key("after");
      w_.value(f.after);
    }
    w_.key("assert");
    w_.value(assertion_name(f.assertion));
    w_.key("count");
    w_.value(f.count);
    if (closest && f.dimension >= 0 && static_cast<std::size_t>(f.dimension) < dims_.size()) {
      w_.key("dimension");
      w_.value(dims_[static_cast<std::size_t>(f.dimension)]);
    }
    if (closest) {
      w_.key("distance");
      w_.value(f.distance);  // null when not finite
    }
    if (f.index >= 0) {
      w_.key("index");
      w_.value(f.index);
    }
    if (!f.keyword.empty()) {
      w_.key("keyword");
      w_.value(f.keyword);
    }
    if (!f.label.empty()) {
      w_.key("label");
      w_.value(f.label);
    }
    w_.key("message");
    w_.value(f.message);
    if (closest) {
      w_.key("phase");
      w_.value(f.phase);
    }
    if (f.point.size() > 0) {
      w_.key("point");
      partial_point(f.point);
    }
    if (closest) {
      w_.key("primitive");
      w_.value(f.primitive);
    }
    if (!f.primitives.empty()) {
      w_.key("primitives");
      strings(f.primitives);
    }
    w_.key("progress");
    w_.value(f.progress);
    w_.key("symbol_path");
    strings(f.symbol_path);
    if (!f.terminal.empty()) {
      w_.key("terminal");
      w_.value(f.terminal);
    }
    w_.end_object();
  }

  void stats(const evaluation::Stats& s) {
    w_.begin_object();
    w_.key("backtracks");
    w_.value(s.backtracks);
    w_.key("conditionings");
    w_.value(s.conditionings);
    w_.key("deepest");
    w_.value(s.deepest);
    w_.key("derivations");
    w_.value(s.derivations);
    if (resolved_.report_elapsed) {
      w_.key("elapsed_ms");
      w_.value(s.elapsed_ms);
    }
    w_.key("evaluations");
    w_.value(s.evaluations);
    w_.end_object();
  }

  JsonWriter& w_;
  const SequenceRequest& resolved_;
  const grammar::Grammar& g_;
  const std::vector<std::string>& dims_;
  ArrayTextCache* cache_;  // may be null
  std::vector<std::size_t> dim_order_, target_order_;
  std::vector<std::size_t> scratch_, given_;  // reused by the small objects (points, target counts)
  std::unordered_map<const primitives::Point*, std::string> transition_text_;  // see transition()
  std::vector<double> last_phase_;             // the phases of the last trajectory written,
  std::string last_phase_text_;                // and their text
};

// The text's size, roughly, so the string grows once: trajectories are the bulk (~20 bytes a double).
std::size_t estimated_size(const evaluation::Result& r, const SequenceRequest& resolved) {
  const std::size_t dims = resolved.library->dims.size();
  const AnswerParts& parts = resolved.parts;
  std::size_t bytes = 1024 + 512 * r.failures.size();
  for (const auto& seq : r.sequences) {
    if (parts.has(AnswerPart::tree))
      bytes += (256 + 64 * resolved.request.targets.size() + 32 * dims) * seq.tree.size();
    if (!parts.any_step_part()) continue;
    for (const auto& s : seq.steps) {
      bytes += 512 + 40 * dims + s.trajectory.phase.size() * (12 + 2 * dims * 22);
      if ((parts.has(AnswerPart::weights) || parts.has(AnswerPart::covariance)) && s.conditioned) {
        const auto* promp = dynamic_cast<const primitives::ProMP*>(s.conditioned.get());
        const std::size_t weights = promp ? static_cast<std::size_t>(promp->mean().size()) : 0;
        bytes += 22 * weights * (parts.has(AnswerPart::covariance) ? weights + 1 : 1);
      }
    }
  }
  return bytes;
}

}  // namespace

void write_sequence_result(JsonWriter& out, const evaluation::Result& result, const SequenceRequest& resolved,
                           ArrayTextCache* cache) {
  out.reserve(estimated_size(result, resolved));
  ResultWriter(out, resolved, cache).result(result);
}

std::string sequence_result_text(const evaluation::Result& result, const SequenceRequest& resolved,
                                 ArrayTextCache* cache) {
  JsonWriter out;
  write_sequence_result(out, result, resolved, cache);
  return out.take();
}

}  // namespace mpseq::api
