#pragma once
// What an evaluation answers (docs/api.md § POST /v1/sequences), in engine terms: the sequences with
// their steps and parse trees, or why there is none.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/grammar/grammar.hpp"
#include "engine/primitives/point.hpp"
#include "engine/primitives/primitive.hpp"

namespace mpseq::evaluation {

enum class Status { solved, unsolvable, budget_exhausted };
enum class Bound { none, max_depth, max_evaluations, deadline, cancelled };

const char* to_string(Status status);
const char* to_string(Bound bound);

// One target or via-point a step consumed, and where along the primitive it passes it.
struct Consumed {
  enum class Kind { target, viapoint };
  Kind kind = Kind::target;
  std::string keyword;      // targets only
  std::string label;        // as the request gave it (may be empty)
  std::uint32_t index = 0;  // position in targets[keyword] or in viapoints
  primitives::Point point;
  double phase = 0.0;
  double distance = 0.0;  // in standard deviations, before conditioning
};

// One primitive of the sequence as the evaluation adapted it.
struct Step {
  grammar::SymbolId terminal = 0;
  std::string primitive;
  primitives::PrimitivePtr conditioned;  // after every conditioning of scheme (10)
  Eigen::VectorXd start;                 // its mean at phase 0
  Eigen::VectorXd end;                   // its endpoint, the next transition
  std::vector<Consumed> consumed;
  // At Options::trajectory_phases, else at trajectory_samples evenly spaced phases (empty for 0).
  primitives::Trajectory trajectory;
};

// The attribute values at a parse-tree node, as counts of what is left.
struct AttributeSummary {
  // The request's (partial) point, or a full state; never null. Shared with the search's states
  // (it is immutable): a tree has two summaries per node.
  std::shared_ptr<const primitives::Point> transition = primitives::no_point();
  std::uint32_t viapoints_left = 0;
  std::vector<std::uint32_t> targets_left;  // per Request::targets entry, same order
};

struct TreeNode {
  grammar::SymbolId symbol = 0;
  bool terminal = false;
  std::optional<grammar::RuleId> rule;  // nonterminals: the rule applied
  double p = 1.0;                       // its probability (1 for terminals)
  AttributeSummary in, out;
  int step = -1;                        // terminals: index into Sequence::steps
  std::vector<std::uint32_t> children;  // indices into Sequence::tree
  std::vector<grammar::Value> values{};  // nonterminals: user attribute values, as declared
};

struct Sequence {
  std::vector<grammar::SymbolId> terminals;
  double probability = 1.0;  // product of the rule probabilities of the derivation
  std::vector<Step> steps;
  std::vector<TreeNode> tree;  // tree[0] is the root; children after their parent (pre-order)
};

// Why a derivation failed, aggregated over every place the same check failed.
struct Failure {
  enum class Assertion {
    reachable_target,      // a target the terminal must consume lies outside its reach
    target_present,        // the terminal's keyword has no point left
    condition,             // conditioning failed numerically
    reachable_transition,  // the primitive cannot start where the previous one ended
    viapoints_empty,       // a complete derivation left via-points unvisited
    max_depth,             // the recursion bound cut a derivation short
    attribute_condition,   // a user attribute condition failed or its expression could not be evaluated
  };
  Assertion assertion = Assertion::reachable_target;
  std::vector<std::string> symbol_path;  // start symbol … failing symbol (first occurrence)
  std::string terminal;                  // the symbol that failed (empty for viapoints_empty)
  std::string primitive;                 // the closest miss among `primitives`
  std::vector<std::string> primitives;   // every primitive that failed this check
  std::string keyword;                   // reachable_target / target_present
  std::string label;
  int index = -1;           // target index in its list, or via-point index
  primitives::Point point;  // the point tested (empty when none)
  double phase = 0.0;
  double distance = 0.0;  // of the closest miss, in σ
  int dimension = -1;     // library index of the worst dimension (per_dimension)
  std::string after;      // the terminal that ran before (empty: at the start)
  std::uint64_t count = 0;
  std::uint32_t progress = 0;  // steps completed before it failed (max over occurrences)
  std::string message;         // one sentence for people
};

struct Stats {
  std::uint64_t evaluations = 0;  // symbol evaluations: terminals run plus rules tried
  std::uint64_t backtracks = 0;   // dead ends abandoned for the next alternative
  std::uint64_t conditionings = 0;
  std::uint64_t derivations = 0;  // complete derivations checked against the start asserts
  std::uint32_t deepest = 0;      // deepest tree level reached
  double elapsed_ms = 0.0;
};

struct Result {
  Status status = Status::solved;
  Bound bound = Bound::none;          // budget_exhausted: which bound
  std::string reason;                 // unsolvable / budget_exhausted: the sentence(s)
  std::vector<Failure> failures;      // most specific first
  std::vector<Sequence> sequences;    // solved (and what was found before a bound hit)
  std::uint32_t draws_completed = 0;  // sample mode
  Stats stats;
};

}  // namespace mpseq::evaluation
