#pragma once
// `mpseq sequence`'s two steps, apart from its flags (server/cli/sequence_command.cpp adds them):
// its files read once, each parsed into the command's FileCatalog and named in the request by its
// path, then the request answered by the sequence handler through that catalog, as the server
// answers a request that names stored resources.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/handler.hpp"
#include "engine/core/expected.hpp"
#include "server/cli/file_catalog.hpp"

namespace mpseq::cli {

struct SequenceArgs {
  std::string grammar, library, request;  // paths; an empty grammar or library: the request's own
  std::vector<std::string> include;
  std::optional<int> samples;
  std::vector<double> phases;
  std::optional<double> duration, rate;
  bool mean_only = false;
};

struct SequenceFiles {
  FileCatalog catalog;  // the --grammar and --library files
  nlohmann::json body;  // the request, naming them by path, with the answer flags as its members
};
Expected<SequenceFiles> read_sequence_files(const SequenceArgs& args);

// The request read (its grammar and library resolved through `catalog`) and answered.
api::Response answer_sequence_files(const nlohmann::json& body, const api::Catalog& catalog);

}  // namespace mpseq::cli
