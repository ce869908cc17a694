#pragma once
// What every subcommand shares: reading input files with a size limit, printing a response.
#include <string>

#include "api/handler.hpp"
#include "api/limits.hpp"
#include "engine/core/expected.hpp"

namespace mpseq::cli {

inline constexpr std::size_t kMaxFileBytes = api::limits::kMaxBodyBytes;  // the same limit as an HTTP body

// The whole file, or an error naming it (missing, unreadable, a directory, over the limit).
Expected<std::string> read_input_file(const std::string& path);

// A file's problems located in it: "tictactoe.grammar:3:5" for a text location, "library.json#/dims/0"
// for a JSON pointer, and the message prefixed with the path.
Error in_file(const std::string& path, Error error);

// Success (2xx): the body on stdout, exit 0. Otherwise: the problem's detail and each located
// error on stderr (and the problem JSON on stdout, for scripts), exit 1.
int emit(const api::Response& response);

// An error before any handler ran (e.g. a file could not be read): message on stderr, exit 1.
int emit_error(const Error& error);

}  // namespace mpseq::cli
