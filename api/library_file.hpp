#pragma once
// A library as a file kept in a repository (examples/tictactoe/library.json): the canonical form
// laid out for a diff, and the comparison of such a file with a library rebuilt from its source.
#include <optional>
#include <string>
#include <string_view>

#include "engine/core/expected.hpp"
#include "engine/primitives/library.hpp"

namespace mpseq::api {

// The canonical form (library_to_json) with one primitive a line, so that a diff of the file shows
// which primitive changed.
std::string library_file_text(const primitives::Library& library);

// Where the library a file holds first differs from `library`; nothing when they are the same.
// Numbers agree to 1e-9 relative (or 1e-12 absolute): the same arithmetic on another machine or
// compiler may round the last bits differently. An error when the text is not JSON.
Expected<std::optional<std::string>> library_file_difference(std::string_view text,
                                                             const primitives::Library& library);

}  // namespace mpseq::api
