#pragma once
// `mpseq serve --preload DIR`: the grammars and libraries of a directory stored at start-up, as if
// each had been uploaded.
#include <string>

#include "api/resource_store.hpp"

namespace mpseq::server {

// Uploads every grammar (*.txt, *.grammar, grammar*.json) and library (library*.json) of `dir`, in
// name order; a file that does not read is logged and skipped.
void preload(api::ResourceStore& store, const std::string& dir);

}  // namespace mpseq::server
