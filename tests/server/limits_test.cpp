// Each limit is written once, in its module's limits.hpp, and what the repository says of it agrees:
// every numeric bound of schemas/*.json and of /openapi.json (the embedded documents the server
// validates with and serves) is the constant it states, and README's limits table names exactly
// the constants of its rows. A bound nobody mapped here fails, as does a table row with a number
// that is not its constant's, so a constant, a schema and the README cannot drift apart again.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/answer_parts.hpp"
#include "api/limits.hpp"
#include "api/resource_handlers.hpp"
#include "api/schema_registry.hpp"
#include "engine/derivation/limits.hpp"
#include "engine/derivation/sampler.hpp"
#include "engine/evaluation/limits.hpp"
#include "engine/evaluation/request.hpp"
#include "engine/grammar/limits.hpp"
#include "engine/grammar/parser.hpp"
#include "engine/induction/induce.hpp"
#include "engine/induction/limits.hpp"
#include "engine/primitives/limits.hpp"
#include "server/config.hpp"
#include "server/limits.hpp"

namespace mpseq {
namespace {

using nlohmann::json;

namespace gl = grammar::limits;
namespace il = induction::limits;
namespace pl = primitives::limits;
namespace el = evaluation::limits;
namespace dl = derivation::limits;
namespace al = api::limits;
namespace sl = server::limits;

// A number a document states, and the constant (or, for a bound that is no limit, the fact) it must be.
struct Bound {
  double value;
  const char* why;
};

double d(double v) {
  return v;
}

// Every numeric bound of the embedded documents, by "file#pointer-to-the-keyword".
const std::map<std::string, Bound>& schema_bounds() {
  static const std::map<std::string, Bound> bounds = {
      // Limits: the constants.
      {"common.json#/definitions/name/maxLength", {d(gl::kMaxNameBytes), "kMaxNameBytes"}},
      {"common.json#/definitions/symbol/maxLength", {d(gl::kMaxNameBytes), "kMaxNameBytes"}},
      {"common.json#/definitions/point/maxProperties", {d(pl::kMaxDims), "primitives kMaxDims"}},
      {"common.json#/definitions/labelled_point/properties/label/maxLength",
       {d(gl::kMaxNameBytes), "kMaxNameBytes"}},
      {"condition_request.json#/properties/points/maxItems",
       {d(pl::kMaxConditionPoints), "kMaxConditionPoints"}},
      {"condition_request.json#/properties/trajectory_samples/maximum",
       {d(pl::kMaxTrajectorySamples), "kMaxTrajectorySamples"}},
      {"demonstrations.json#/properties/dims/maxItems", {d(pl::kMaxDims), "primitives kMaxDims"}},
      {"demonstrations.json#/properties/basis/properties/n/maximum",
       {d(pl::kMaxBasisFunctions), "kMaxBasisFunctions"}},
      {"demonstrations.json#/properties/demonstrations/maxItems",
       {d(pl::kMaxDemonstrations), "kMaxDemonstrations"}},
      {"grammar.json#/definitions/expression/maxLength", {d(gl::kMaxExpressionBytes), "kMaxExpressionBytes"}},
      {"grammar.json#/properties/name/maxLength", {d(gl::kMaxNameBytes), "kMaxNameBytes"}},
      {"grammar.json#/properties/start/maxItems", {d(gl::kMaxStartSymbols), "kMaxStartSymbols"}},
      {"grammar.json#/properties/rules/maxItems", {d(gl::kMaxRules), "kMaxRules"}},
      {"grammar.json#/properties/rules/items/properties/rhs/maxItems",
       {d(gl::kMaxRhsLength), "kMaxRhsLength"}},
      {"grammar.json#/properties/rules/items/properties/assign/maxItems",
       {d(gl::kMaxStatements), "kMaxStatements"}},
      {"grammar.json#/properties/rules/items/properties/assign/items/properties/target/maxLength",
       {d(gl::kMaxReferenceBytes), "kMaxReferenceBytes"}},
      {"grammar.json#/properties/rules/items/properties/conditions/maxItems",
       {d(gl::kMaxStatements), "kMaxStatements"}},
      {"grammar.json#/properties/attributes/maxItems", {d(gl::kMaxDeclarations), "kMaxDeclarations"}},
      {"grammar.json#/properties/terminals/maxProperties", {d(gl::kMaxSymbols), "kMaxSymbols"}},
      {"grammar.json#/properties/terminals/additionalProperties/properties/keywords/maxItems",
       {d(gl::kMaxKeywords), "kMaxKeywords"}},
      {"induction_request.json#/properties/sequences/maxItems", {d(il::kMaxSequences), "kMaxSequences"}},
      {"induction_request.json#/properties/sequences/items/oneOf/1/properties/count/maximum",
       {d(il::kMaxCount), "kMaxCount"}},
      {"induction_request.json#/properties/terminals/maxProperties", {d(il::kMaxTerminals), "kMaxTerminals"}},
      {"induction_request.json#/properties/terminals/additionalProperties/properties/keywords/maxItems",
       {d(gl::kMaxKeywords), "kMaxKeywords"}},
      {"induction_request.json#/properties/options/properties/beam_width/maximum",
       {d(il::kMaxBeamWidth), "kMaxBeamWidth"}},
      {"induction_request.json#/properties/options/properties/expansions/maximum",
       {d(il::kMaxExpansions), "kMaxExpansions"}},
      {"induction_request.json#/properties/options/properties/patience/maximum",
       {d(il::kMaxExpansions), "kMaxExpansions"}},
      {"induction_request.json#/properties/options/properties/mcmc_steps/maximum",
       {d(il::kMaxProposals), "kMaxProposals"}},
      {"induction_request.json#/properties/options/properties/mcmc_patience/maximum",
       {d(il::kMaxProposals), "kMaxProposals"}},
      {"induction_request.json#/properties/options/properties/temperature/minimum",
       {il::kMinPositive, "kMinPositive"}},
      {"induction_request.json#/properties/options/properties/temperature/maximum",
       {il::kMaxWeight, "kMaxWeight"}},
      {"induction_request.json#/properties/options/properties/max_proposals/maximum",
       {d(il::kMaxProposals), "kMaxProposals"}},
      {"induction_request.json#/properties/options/properties/max_chunk_length/minimum",
       {d(il::kMinChunkLength), "kMinChunkLength"}},
      {"induction_request.json#/properties/options/properties/max_chunk_length/maximum",
       {d(il::kMaxChunkLength), "kMaxChunkLength"}},
      {"induction_request.json#/properties/options/properties/likelihood_weight/maximum",
       {il::kMaxWeight, "kMaxWeight"}},
      {"induction_request.json#/properties/options/properties/prior_weight/maximum",
       {il::kMaxWeight, "kMaxWeight"}},
      {"induction_request.json#/properties/options/properties/dirichlet_weight/maximum",
       {il::kMaxWeight, "kMaxWeight"}},
      {"induction_request.json#/properties/options/properties/dirichlet_alpha/minimum",
       {il::kMinPositive, "kMinPositive"}},
      {"induction_request.json#/properties/options/properties/dirichlet_alpha/maximum",
       {il::kMaxWeight, "kMaxWeight"}},
      {"induction_request.json#/properties/options/properties/poisson_mean/minimum",
       {il::kMinPositive, "kMinPositive"}},
      {"induction_request.json#/properties/options/properties/poisson_mean/maximum",
       {il::kMaxPoissonMean, "kMaxPoissonMean"}},
      {"induction_request.json#/properties/options/properties/em_iterations/maximum",
       {d(il::kMaxEmIterations), "kMaxEmIterations"}},
      {"induction_request.json#/properties/options/properties/k_sigma/minimum",
       {il::kMinPositive, "kMinPositive"}},
      {"induction_request.json#/properties/options/properties/k_sigma/maximum",
       {il::kMaxWeight, "kMaxWeight"}},
      {"induction_request.json#/definitions/terminals/maxItems",
       {d(il::kMaxSequenceSymbols), "kMaxSequenceSymbols"}},
      {"library.json#/properties/name/maxLength", {d(gl::kMaxNameBytes), "kMaxNameBytes"}},
      {"library.json#/properties/dims/maxItems", {d(pl::kMaxDims), "primitives kMaxDims"}},
      {"library.json#/properties/primitives/maxProperties", {d(pl::kMaxPrimitives), "kMaxPrimitives"}},
      {"openapi.json#/paths/~1v1~1grammars/get/parameters/0/schema/maximum",
       {d(al::kMaxPageSize), "kMaxPageSize"}},
      {"openapi.json#/paths/~1v1~1libraries/get/parameters/0/schema/maximum",
       {d(al::kMaxPageSize), "kMaxPageSize"}},
      {"parse_request.json#/properties/sequence/maxItems", {d(gl::kMaxSequenceLength), "kMaxSequenceLength"}},
      {"primitive.json#/properties/basis/properties/n/maximum",
       {d(pl::kMaxBasisFunctions), "kMaxBasisFunctions"}},
      {"sample_request.json#/properties/n/maximum", {d(dl::kMaxSamples), "kMaxSamples"}},
      {"sample_request.json#/properties/max_depth/maximum", {d(dl::kMaxSampleDepth), "kMaxSampleDepth"}},
      {"sequence_request.json#/properties/grammar/oneOf/0/maxLength",
       {d(gl::kMaxDocumentBytes), "kMaxDocumentBytes"}},
      {"sequence_request.json#/properties/library/oneOf/0/maxLength",
       {d(gl::kMaxNameBytes), "kMaxNameBytes"}},
      {"sequence_request.json#/properties/viapoints/maxItems", {d(el::kMaxViapoints), "kMaxViapoints"}},
      {"sequence_request.json#/properties/targets/maxProperties", {d(el::kMaxTargetKeys), "kMaxTargetKeys"}},
      {"sequence_request.json#/properties/targets/additionalProperties/maxItems",
       {d(el::kMaxTargetsPerKey), "kMaxTargetsPerKey"}},
      {"sequence_request.json#/properties/n/maximum", {d(al::kMaxSequenceDraws), "kMaxSequenceDraws"}},
      {"sequence_request.json#/properties/k/maximum", {d(el::kMaxK), "kMaxK"}},
      {"sequence_request.json#/properties/options/properties/max_depth/maximum",
       {d(al::kMaxSequenceDepth), "kMaxSequenceDepth"}},
      {"sequence_request.json#/properties/options/properties/max_evaluations/maximum",
       {d(al::kMaxEvaluations), "kMaxEvaluations"}},
      {"sequence_request.json#/properties/options/properties/deadline_ms/maximum",
       {al::kMaxDeadlineMs, "kMaxDeadlineMs"}},
      {"sequence_request.json#/properties/options/properties/trajectory_samples/maximum",
       {d(el::kMaxTrajectoryPhases), "kMaxTrajectoryPhases"}},
      {"sequence_request.json#/properties/options/properties/trajectory/properties/samples/maximum",
       {d(el::kMaxTrajectoryPhases), "kMaxTrajectoryPhases"}},
      {"sequence_request.json#/properties/options/properties/trajectory/properties/phases/maxItems",
       {d(el::kMaxTrajectoryPhases), "kMaxTrajectoryPhases"}},
      {"sequence_request.json#/properties/include/maxItems",
       {d(std::size(api::kAnswerPartNames)), "the parts an answer can include"}},
      {"tictactoe_move_request.json#/properties/stones/items/maxLength",
       {d(gl::kMaxNameBytes), "kMaxNameBytes"}},

      // Facts, not limits: a lower bound of "at least one", a range of [0, 1], the board's nine fields.
      {"common.json#/definitions/name/minLength", {1, "a name is not empty"}},
      {"common.json#/definitions/symbol/minLength", {1, "a symbol is not empty"}},
      {"common.json#/definitions/labelled_point/properties/noise/exclusiveMinimum", {0, "a variance"}},
      {"common.json#/definitions/seed/minimum", {0, "an unsigned 64-bit seed"}},
      {"common.json#/definitions/probability/minimum", {0, "a probability"}},
      {"common.json#/definitions/probability/maximum", {1, "a probability"}},
      {"condition_request.json#/properties/points/items/properties/phase/minimum", {0, "a phase"}},
      {"condition_request.json#/properties/points/items/properties/phase/maximum", {1, "a phase"}},
      {"condition_request.json#/properties/points/items/properties/noise/exclusiveMinimum",
       {0, "a variance"}},
      {"condition_request.json#/properties/trajectory_samples/minimum", {1, "a trajectory has a sample"}},
      {"condition_request.json#/properties/options/properties/k_sigma/exclusiveMinimum", {0, "a width"}},
      {"demonstrations.json#/properties/dims/minItems", {1, "a primitive has a dimension"}},
      {"demonstrations.json#/properties/basis/properties/n/minimum", {1, "a basis has a function"}},
      {"demonstrations.json#/properties/basis/properties/overlap/exclusiveMinimum", {0, "overlap in (0, 1)"}},
      {"demonstrations.json#/properties/basis/properties/overlap/exclusiveMaximum", {1, "overlap in (0, 1)"}},
      {"demonstrations.json#/properties/demonstrations/minItems", {1, "learning needs a demonstration"}},
      {"demonstrations.json#/properties/demonstrations/items/properties/points/minItems", {1, "a sample"}},
      {"grammar.json#/definitions/expression/minLength", {1, "an expression is not empty"}},
      {"grammar.json#/properties/rules/minItems", {1, "a grammar has a rule"}},
      {"grammar.json#/properties/rules/items/properties/rhs/minItems", {1, "a right-hand side is not empty"}},
      {"grammar.json#/properties/rules/items/properties/p/minimum", {0, "a probability"}},
      {"grammar.json#/properties/rules/items/properties/p/maximum", {1, "a probability"}},
      {"grammar.json#/properties/rules/items/properties/assign/items/properties/target/minLength",
       {3, "\"A.x\""}},
      {"induction_request.json#/properties/sequences/minItems", {1, "induction needs a demonstration"}},
      {"induction_request.json#/properties/sequences/items/oneOf/1/properties/count/minimum", {1, "a count"}},
      {"induction_request.json#/properties/options/properties/beam_width/minimum",
       {1, "a beam holds a grammar"}},
      {"induction_request.json#/properties/options/properties/expansions/minimum", {1, "a count"}},
      {"induction_request.json#/properties/options/properties/patience/minimum", {0, "a count"}},
      {"induction_request.json#/properties/options/properties/mcmc_steps/minimum", {0, "a count"}},
      {"induction_request.json#/properties/options/properties/mcmc_patience/minimum", {1, "a count"}},
      {"induction_request.json#/properties/options/properties/max_proposals/minimum", {1, "a count"}},
      {"induction_request.json#/properties/options/properties/likelihood_weight/minimum", {0, "a weight"}},
      {"induction_request.json#/properties/options/properties/prior_weight/minimum", {0, "a weight"}},
      {"induction_request.json#/properties/options/properties/dirichlet_weight/minimum", {0, "a weight"}},
      {"induction_request.json#/properties/options/properties/em_iterations/minimum", {0, "a count"}},
      {"induction_request.json#/definitions/terminals/minItems", {1, "a demonstration is not empty"}},
      {"induction_response.json#/properties/report/properties/demonstrations/minimum", {1, "a count"}},
      {"induction_response.json#/properties/report/properties/distinct/minimum", {1, "a count"}},
      {"induction_response.json#/properties/report/properties/rules/minimum", {1, "a count"}},
      {"induction_response.json#/properties/report/properties/nonterminals/minimum", {1, "a count"}},
      {"induction_response.json#/properties/report/properties/proposals/minimum", {0, "a count"}},
      {"induction_response.json#/properties/report/properties/accepted/minimum", {0, "a count"}},
      {"induction_response.json#/properties/report/properties/beam_levels/minimum", {0, "a count"}},
      {"induction_response.json#/properties/report/properties/mcmc_steps/minimum", {0, "a count"}},
      {"induction_response.json#/properties/report/properties/unconnectible/minimum", {0, "a count"}},
      {"induction_response.json#/properties/report/properties/seconds/minimum", {0, "a duration"}},
      {"library.json#/properties/dims/minItems", {1, "a library has a dimension"}},
      {"openapi.json#/paths/~1v1~1grammars/get/parameters/0/schema/minimum", {1, "a page holds a resource"}},
      {"openapi.json#/paths/~1v1~1libraries/get/parameters/0/schema/minimum", {1, "a page holds a resource"}},
      {"parse_response.json#/properties/probability/minimum", {0, "a probability"}},
      {"primitive.json#/properties/basis/properties/n/minimum", {1, "a basis has a function"}},
      {"primitive.json#/properties/basis/properties/overlap/exclusiveMinimum", {0, "overlap in (0, 1)"}},
      {"primitive.json#/properties/basis/properties/overlap/exclusiveMaximum", {1, "overlap in (0, 1)"}},
      {"primitive.json#/properties/noise/oneOf/0/minimum", {0, "a variance"}},
      {"primitive.json#/properties/noise/oneOf/1/items/minimum", {0, "a variance"}},
      {"problem.json#/properties/status/minimum", {400, "an HTTP error status"}},
      {"problem.json#/properties/status/maximum", {599, "an HTTP error status"}},
      {"sample_request.json#/properties/n/minimum", {1, "a count"}},
      {"sample_request.json#/properties/max_depth/minimum", {1, "the root is depth 1"}},
      {"sequence.json#/properties/progress/properties/evaluations/minimum", {0, "a count"}},
      {"sequence.json#/definitions/consumed/properties/index/minimum", {0, "an index"}},
      {"sequence.json#/definitions/consumed/properties/phase/minimum", {0, "a phase"}},
      {"sequence.json#/definitions/consumed/properties/phase/maximum", {1, "a phase"}},
      {"sequence_request.json#/properties/grammar/oneOf/0/minLength", {1, "an id, name or notation"}},
      {"sequence_request.json#/properties/library/oneOf/0/minLength", {1, "an id or name"}},
      {"sequence_request.json#/properties/n/minimum", {1, "a count"}},
      {"sequence_request.json#/properties/k/minimum", {1, "a count"}},
      {"sequence_request.json#/properties/options/properties/k_sigma/exclusiveMinimum", {0, "a width"}},
      {"sequence_request.json#/properties/options/properties/max_depth/minimum", {1, "the root is depth 1"}},
      {"sequence_request.json#/properties/options/properties/max_evaluations/minimum", {1, "a count"}},
      {"sequence_request.json#/properties/options/properties/deadline_ms/exclusiveMinimum",
       {0, "a duration"}},
      {"sequence_request.json#/properties/options/properties/trajectory_samples/minimum",
       {0, "0: no trajectories"}},
      {"sequence_request.json#/properties/options/properties/trajectory/properties/samples/minimum",
       {0, "0: no trajectories"}},
      {"sequence_request.json#/properties/options/properties/trajectory/properties/phases/minItems",
       {1, "a phase"}},
      {"sequence_request.json#/properties/options/properties/trajectory/properties/phases/items/minimum",
       {0, "a phase"}},
      {"sequence_request.json#/properties/options/properties/trajectory/properties/phases/items/maximum",
       {1, "a phase"}},
      {"sequence_request.json#/properties/options/properties/trajectory/properties/duration/exclusiveMinimum",
       {0, "a duration"}},
      {"sequence_request.json#/properties/options/properties/trajectory/properties/rate/exclusiveMinimum",
       {0, "a rate"}},
      {"tictactoe_move.json#/properties/field/minimum", {0, "the board's fields 0..8"}},
      {"tictactoe_move.json#/properties/field/maximum", {8, "the board's fields 0..8"}},
      {"tictactoe_move_request.json#/properties/board/minLength", {9, "the board's nine fields"}},
      {"tictactoe_move_request.json#/properties/board/maxLength", {9, "the board's nine fields"}},
      {"tictactoe_move_request.json#/properties/stones/maxItems", {9, "no more stones than fields"}},
  };
  return bounds;
}

const std::set<std::string> kBoundKeywords = {
    "maximum",  "minimum",   "exclusiveMaximum", "exclusiveMinimum", "maxItems",
    "minItems", "maxLength", "minLength",        "maxProperties",    "minProperties"};

std::string escaped(const std::string& key) {
  std::string out;
  for (char c : key) out += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
  return out;
}

// Every numeric bound keyword under `j`, as "pointer" -> value.
void collect_bounds(const json& j, const std::string& pointer, std::map<std::string, double>& out) {
  if (j.is_object()) {
    for (const auto& [key, value] : j.items()) {
      const std::string at = pointer + "/" + escaped(key);
      if (kBoundKeywords.count(key) && value.is_number())
        out[at] = value.get<double>();
      else
        collect_bounds(value, at, out);
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) collect_bounds(j[i], pointer + "/" + std::to_string(i), out);
  }
}

std::map<std::string, double> bounds_of(const std::vector<api::EmbeddedSchema>& documents) {
  std::map<std::string, double> found;
  for (const auto& s : documents) {
    std::map<std::string, double> in_file;
    collect_bounds(json::parse(s.text), "", in_file);
    for (const auto& [pointer, value] : in_file) found[std::string(s.file) + "#" + pointer] = value;
  }
  return found;
}

// The bounds of `documents` that are not what schema_bounds() says, one line each; empty when all agree.
std::vector<std::string> disagreements(const std::vector<api::EmbeddedSchema>& documents) {
  std::vector<std::string> out;
  const auto found = bounds_of(documents);
  const auto& expected = schema_bounds();
  for (const auto& [where, value] : found) {
    const auto it = expected.find(where);
    if (it == expected.end())
      out.push_back(where + " = " + json(value).dump() + " is mapped to no constant");
    else if (value != it->second.value)
      out.push_back(where + " = " + json(value).dump() + ", but " + it->second.why + " is " +
                    json(it->second.value).dump());
  }
  for (const auto& [where, bound] : expected)
    if (!found.count(where)) out.push_back(where + " (" + bound.why + ") is in no document");
  return out;
}

TEST(Limits, EveryBoundOfTheSchemasAndOfOpenapiIsTheConstantItStates) {
  const auto& documents = api::embedded_schemas();
  ASSERT_TRUE(std::any_of(documents.begin(), documents.end(),
                          [](const auto& s) { return s.file == "openapi.json"; }));
  for (const auto& line : disagreements(documents)) ADD_FAILURE() << line;
}

// The check above fails, and names the place, when a schema's number or a constant moves alone.
TEST(Limits, ASchemaBoundThatDriftsFromItsConstantIsCaught) {
  std::vector<std::string> texts;
  std::vector<api::EmbeddedSchema> documents;
  for (const auto& s : api::embedded_schemas()) {
    json j = json::parse(s.text);
    if (s.file == "primitive.json") j["properties"]["basis"]["properties"]["n"]["maximum"] = 1000;
    if (s.file == "library.json") j["properties"]["dims"]["minProperties"] = 1;
    texts.push_back(j.dump());
  }
  for (std::size_t i = 0; i < texts.size(); ++i)
    documents.push_back({api::embedded_schemas()[i].file, texts[i]});
  const auto lines = disagreements(documents);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_NE(lines[0].find("library.json#/properties/dims/minProperties = 1.0 is mapped to no constant"),
            std::string::npos)
      << lines[0];
  EXPECT_NE(
      lines[1].find(
          "primitive.json#/properties/basis/properties/n/maximum = 1000.0, but kMaxBasisFunctions is 200.0"),
      std::string::npos)
      << lines[1];
}

// The numbers of one README table cell, in order: "65 536" and "1 024" are one number each,
// "64 KiB" and "8 MiB" are bytes, "4 M" millions, "10⁹" a power of ten; "UTF-8" is no number.
std::vector<double> numbers_in(std::string text) {
  text = std::regex_replace(text, std::regex("UTF-8"), "UTF");
  std::vector<double> out;
  static const std::regex number(R"((\d{1,3}(?: \d{3})+|\d+)(⁹|⁶)?( KiB| MiB| M\b)?)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), number); it != std::sregex_iterator(); ++it) {
    std::string digits = (*it)[1];
    digits.erase(std::remove(digits.begin(), digits.end(), ' '), digits.end());
    double v = std::stod(digits);
    if ((*it)[2] == "⁹") v = std::pow(v, 9);
    if ((*it)[2] == "⁶") v = std::pow(v, 6);
    if ((*it)[3] == " KiB") v *= 1024;
    if ((*it)[3] == " MiB") v *= 1024 * 1024;
    if ((*it)[3] == " M") v *= 1e6;
    out.push_back(v);
  }
  return out;
}

// README.md's limits table: the first cell of each row -> the numbers of the second.
std::map<std::string, std::vector<double>> readme_limits_table(const std::string& readme) {
  std::map<std::string, std::vector<double>> rows;
  const auto section = readme.find("\n## Limits\n");
  if (section == std::string::npos) return rows;
  std::istringstream in(readme.substr(section + 1));
  std::string line;
  std::getline(in, line);  // the heading
  bool in_table = false;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) break;
    if (line.rfind("|-", 0) == 0) continue;  // the rule under the header
    if (line.rfind("| ", 0) != 0) {
      if (in_table) break;
      continue;
    }
    in_table = true;
    const auto bar = line.find(" | ");
    if (bar == std::string::npos) continue;
    const std::string what = line.substr(2, bar - 2);
    if (what == "what") continue;
    rows[what] = numbers_in(line.substr(bar + 3));
  }
  return rows;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Each row's numbers, in the order README writes them: constants, and the defaults the row quotes.
std::map<std::string, std::vector<double>> expected_readme_rows() {
  const evaluation::Options evaluation_defaults;
  const grammar::ParseOptions parse_defaults;
  const induction::InductionOptions induction_defaults;
  const server::ServerConfig server_defaults;
  return {
      {"HTTP body, grammar or library file", {d(al::kMaxBodyBytes)}},
      {"JSON nesting", {d(al::kMaxJsonDepth)}},
      {"grammar",
       {d(gl::kMaxSymbols), d(gl::kMaxRules), d(gl::kMaxRhsLength), d(gl::kMaxStartSymbols),
        d(gl::kMaxKeywords), d(gl::kMaxLineBytes), d(gl::kMaxNameBytes)}},
      {"attributes",
       {d(gl::kMaxDeclarations), d(gl::kMaxStatements), d(gl::kMaxStatements), d(gl::kMaxExpressionBytes),
        d(gl::kMaxExpressionNodes), d(gl::kMaxExpressionNesting), d(gl::kMaxReferenceBytes)}},
      {"parse", {d(gl::kMaxSequenceLength), d(parse_defaults.max_items), d(parse_defaults.max_steps)}},
      {"sample", {d(dl::kMaxSamples), d(dl::kMaxSampleDepth)}},
      {"primitives",
       {d(pl::kMaxBasisFunctions), d(pl::kMaxWeights), d(pl::kMaxDims), d(pl::kMaxPrimitives),
        d(pl::kMaxDemonstrations), d(pl::kMaxConditionPoints), d(pl::kMaxTrajectorySamples)}},
      {"evaluation",
       {d(al::kMaxSequenceDraws), d(el::kMaxDraws), d(el::kMaxK), d(el::kMaxViapoints), d(el::kMaxTargetKeys),
        d(el::kMaxTargetsPerKey), d(el::kMaxTrajectoryPhases), d(evaluation_defaults.max_depth),
        d(evaluation_defaults.max_evaluations), evaluation_defaults.deadline_ms, d(al::kMaxSequenceDepth),
        d(al::kMaxEvaluations), al::kMaxDeadlineMs, server_defaults.deadline_ms / 1000.0}},
      {"listing", {d(al::kMaxPageSize), d(api::kDefaultPageSize)}},
      {"induction",
       {d(il::kMaxSequences), d(il::kMaxDistinctSequences), d(il::kMaxSequenceSymbols),
        d(il::kMaxTotalSymbols), d(il::kMaxTerminals), d(il::kMaxCount), d(il::kMaxBeamWidth),
        d(induction_defaults.max_proposals), d(il::kMaxProposals), sl::kInduceTimeLimitSeconds}},
      {"server",
       {d(sl::kQueuePerThread), 503 /* the status of a full queue */, d(server_defaults.http_threads),
        d(sl::kListenBacklog), 5 /* httplib's own backlog, a fact */, d(server_defaults.read_timeout_s),
        d(server_defaults.keep_alive_max)}},
  };
}

TEST(Limits, ReadmesLimitsTableStatesTheConstants) {
  const auto rows = readme_limits_table(read_file(std::string(MPSEQ_SOURCE_DIR) + "/README.md"));
  const auto expected = expected_readme_rows();
  for (const auto& [what, numbers] : expected) {
    const auto it = rows.find(what);
    if (it == rows.end()) {
      ADD_FAILURE() << "README's limits table has no row '" << what << "'";
      continue;
    }
    EXPECT_EQ(it->second, numbers) << "README's row '" << what << "'";
  }
  for (const auto& [what, numbers] : rows)
    EXPECT_TRUE(expected.count(what)) << "README's limits row '" << what << "' is checked against nothing";
  // One number in the table stands for three settings.
  const server::ServerConfig c;
  EXPECT_EQ(c.write_timeout_s, c.read_timeout_s);
  EXPECT_EQ(c.keep_alive_timeout_s, c.read_timeout_s);
  EXPECT_EQ(c.max_body_bytes, al::kMaxBodyBytes);
}

TEST(Limits, TheTablesNumbersAreReadAsWritten) {
  EXPECT_EQ(numbers_in("65 536 symbols, 64 KiB a line, 8 MiB, 4 M items, 10⁹, UTF-8 only, 1 000 000 in all"),
            (std::vector<double>{65536, 65536, 8388608, 4e6, 1e9, 1e6}));
}

}  // namespace
}  // namespace mpseq
