#pragma once
// The tic-tac-toe example (examples/tictactoe) held under its name, as `mpseq serve --preload
// examples/tictactoe` stores it: for in-process tests and benchmarks of the handlers that look the
// grammar and library up by name. Header-only: its users link mpseq_api, the support library does
// not. MPSEQ_SOURCE_DIR is the checkout (set by tests/ and bench/).
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/grammar_json.hpp"
#include "api/handler.hpp"
#include "api/library_json.hpp"

namespace mpseq::testing {

// The text of examples/tictactoe/<file>.
inline std::string tictactoe_example_file(const std::string& file) {
  const std::string path = std::string(MPSEQ_SOURCE_DIR) + "/examples/tictactoe/" + file;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class ExampleCatalog : public api::Catalog {
 public:
  ExampleCatalog() {
    auto g = api::load_grammar(tictactoe_example_file("grammar.txt"));
    auto l = api::library_from_json(nlohmann::json::parse(tictactoe_example_file("library.json")));
    if (!g || !l) throw std::runtime_error("examples/tictactoe does not load");
    grammar_ = *g;
    library_ = *l;
  }
  Expected<std::shared_ptr<const grammar::Grammar>> grammar(std::string_view name) const override {
    ++lookups;
    return name == "tictactoe" ? grammar_ : nullptr;
  }
  Expected<std::shared_ptr<const primitives::Library>> library(std::string_view name) const override {
    ++lookups;
    return name == "tictactoe" ? library_ : nullptr;
  }
  mutable int lookups = 0;  // how often a handler asked

 private:
  std::shared_ptr<const grammar::Grammar> grammar_;
  std::shared_ptr<const primitives::Library> library_;
};

}  // namespace mpseq::testing
