#pragma once
// The files a command names, each read and parsed once, as the catalog its request resolves them
// through (api/handler.hpp): the request names a file by its path as a request to the server names
// a stored resource by its id or name, so the handler takes the parsed grammar and library instead
// of reading them again.
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "api/handler.hpp"
#include "engine/core/expected.hpp"

namespace mpseq::cli {

class FileCatalog : public api::Catalog {
 public:
  // A grammar file (the text notation, NLTK or JSON) or a library JSON file, under its path. A
  // problem is located in the file ("tictactoe.grammar:3:5", "library.json#/dims/0").
  Expected<void> add_grammar(const std::string& path);
  Expected<void> add_library(const std::string& path);

  // By path; nothing for a path no add_ named. Never unavailable: the files are read already.
  Expected<std::shared_ptr<const grammar::Grammar>> grammar(std::string_view path) const override;
  Expected<std::shared_ptr<const primitives::Library>> library(std::string_view path) const override;

 private:
  std::map<std::string, std::shared_ptr<const grammar::Grammar>, std::less<>> grammars_;
  std::map<std::string, std::shared_ptr<const primitives::Library>, std::less<>> libraries_;
};

}  // namespace mpseq::cli
