#include "server/cli/file_catalog.hpp"

#include <utility>

#include "api/grammar_json.hpp"
#include "api/json_body.hpp"
#include "api/library_json.hpp"
#include "server/cli/cli_io.hpp"

namespace mpseq::cli {

Expected<void> FileCatalog::add_grammar(const std::string& path) {
  auto text = read_input_file(path);
  if (!text) return text.take_error();
  auto grammar = api::load_grammar(*text);
  if (!grammar) return in_file(path, grammar.take_error());
  grammars_[path] = std::move(grammar).value();
  return {};
}

Expected<void> FileCatalog::add_library(const std::string& path) {
  auto text = read_input_file(path);
  if (!text) return text.take_error();
  auto json = api::parse_json_body(*text);
  if (!json) return in_file(path, json.take_error());
  auto library = api::library_from_json(*json);
  if (!library) return in_file(path, library.take_error());
  libraries_[path] = std::move(library).value();
  return {};
}

Expected<std::shared_ptr<const grammar::Grammar>> FileCatalog::grammar(std::string_view path) const {
  const auto it = grammars_.find(path);
  return it == grammars_.end() ? nullptr : it->second;
}

Expected<std::shared_ptr<const primitives::Library>> FileCatalog::library(std::string_view path) const {
  const auto it = libraries_.find(path);
  return it == libraries_.end() ? nullptr : it->second;
}

}  // namespace mpseq::cli
