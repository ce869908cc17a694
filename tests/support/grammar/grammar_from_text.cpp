#include "grammar_from_text.hpp"

#include <stdexcept>
#include <string>

#include "engine/grammar/notation.hpp"

namespace mpseq::testing {

std::shared_ptr<const grammar::Grammar> make_grammar(std::string_view text) {
  auto spec = grammar::parse_notation(text);
  if (!spec) throw std::runtime_error("make_grammar: " + spec.error().message);
  auto built = grammar::Grammar::build(std::move(spec).value());
  if (!built) {
    std::string all = built.error().message;
    for (const auto& p : built.error().problems) all += "; " + p.where + " " + p.message;
    throw std::runtime_error("make_grammar: " + all);
  }
  return std::make_shared<const grammar::Grammar>(std::move(built).value());
}

}  // namespace mpseq::testing
