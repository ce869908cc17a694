#pragma once
// Why an evaluation found nothing: every failed assert, aggregated (the same check failing in many
// branches is one entry with a count), ranked most specific first — the one that failed furthest
// into a derivation — and told in a sentence a non-expert understands.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "engine/derivation/search.hpp"
#include "engine/evaluation/request.hpp"
#include "engine/evaluation/result.hpp"
#include "engine/evaluation/terminal_scheme.hpp"
#include "engine/grammar/grammar.hpp"
#include "engine/primitives/library.hpp"

namespace mpseq::evaluation {

// The symbol path of a failure, spelt out only by failures(): it must stay callable until then.
using derivation::SymbolPath;

class Explanation {
 public:
  Explanation(const grammar::Grammar& grammar, const primitives::Library& library, const Request& request);

  // A terminal's assert failed after `progress` steps; `after` is the terminal run just before, if any.
  void terminal_failed(grammar::SymbolId terminal, const TerminalFailure& failure, std::uint32_t progress,
                       std::optional<grammar::SymbolId> after, const SymbolPath& path);
  // An optional via-point was not passed by this terminal (kept for the closest miss).
  void viapoint_missed(grammar::SymbolId terminal, const ViapointMiss& miss);
  // A complete derivation left via-point `index` unvisited.
  void viapoints_left(std::uint32_t index, std::uint32_t progress, const SymbolPath& path);
  // The recursion bound cut the derivation at nonterminal `symbol`.
  void depth_cut(grammar::SymbolId symbol, std::uint32_t progress, const SymbolPath& path);
  // A user attribute statement of a rule of `nonterminal` failed (attribute_program.hpp): a condition
  // was false, or an expression hit a run-time error.
  void attribute_failed(grammar::SymbolId nonterminal, const std::string& reason, std::uint32_t progress,
                        const SymbolPath& path);

  bool empty() const { return entries_.empty(); }
  // Most specific first, each with its sentence.
  std::vector<Failure> failures() const;
  // The reason of an unsolvable result: the most specific failures as sentences.
  static std::string summarise(const std::vector<Failure>& failures, std::size_t at_most = 3);
  // Result::reason: why an unsolvable result found nothing (its most specific failures), or which
  // bound stopped the search, after how much work, with the most specific failure so far. Empty when
  // solved.
  static std::string reason(const Result& result, const Request& request);

 private:
  using Key = std::tuple<int, int, int, int, int>;
  Failure& entry(const Key& key, Failure::Assertion assertion, std::uint32_t progress,
                 const SymbolPath& path);
  std::string describe(const Failure& f) const;
  std::string target_name(const std::string& keyword, const std::string& label, int index) const;
  std::string viapoint_name(int index) const;
  std::string miss_text(double distance, int dimension) const;

  const grammar::Grammar& grammar_;
  const primitives::Library& library_;
  const Request& request_;
  std::map<Key, Failure> entries_;
  std::map<Key, SymbolPath> paths_;  // of each entry's deepest occurrence
  std::map<Key, std::uint64_t> order_;
  std::map<Key, std::vector<grammar::SymbolId>> tried_;     // terminals that failed it, in symbol order
  std::map<std::uint32_t, Failure> closest_viapoint_miss_;  // via-point index → closest miss
  std::map<std::string, int> attribute_reasons_;            // reason → its number in keys
};

std::string format_point(const primitives::Point& point, const std::vector<std::string>& dims);

}  // namespace mpseq::evaluation
