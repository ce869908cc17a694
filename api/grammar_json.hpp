#pragma once
// JSON <-> grammars (docs/api.md § Grammars), loading a grammar document in any of its three forms, and
// derivation trees as JSON. The only place grammar engine types meet nlohmann::json.
#include <memory>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "engine/core/expected.hpp"
#include "engine/grammar/derivation.hpp"
#include "engine/grammar/grammar.hpp"

namespace mpseq::api {

enum class GrammarFormat { automatic, text, nltk, json };
const char* to_string(GrammarFormat format);

// The JSON form read strictly: unknown members, wrong types, invalid names and the size limits of
// engine/grammar/limits.hpp are problems at their JSON pointers ("/rules/3/p"). A rule's "p" may be
// left out and is then 1 (a nonterminal with several rules must give them); "start" left out means
// the notation's default. The result still needs validation (grammar::validate).
Expected<grammar::GrammarSpec> grammar_spec_from_json(const nlohmann::json& json);

// The canonical JSON form, used for content hashes: every member present, "start" resolved, keys
// sorted, terminal entries as written.
nlohmann::json grammar_to_json(const grammar::GrammarSpec& spec);

// The canonical text notation (grammar::print_notation).
std::string grammar_to_text(const grammar::GrammarSpec& spec);

// Reads a document in the text notation, NLTK's notation or JSON (told apart by content: JSON
// starts with '{', NLTK uses quotes, [p] or %start), without building it.
Expected<grammar::GrammarSpec> read_grammar_spec(std::string_view document,
                                                 GrammarFormat format = GrammarFormat::automatic,
                                                 GrammarFormat* detected = nullptr);

// The format a document is in, by content.
GrammarFormat detect_grammar_format(std::string_view document);

// Reads, validates (every problem, advisory ones included) and builds. Fails with all problems.
Expected<std::shared_ptr<const grammar::Grammar>> load_grammar(std::string_view document);
Expected<std::shared_ptr<const grammar::Grammar>> load_grammar(std::string_view document,
                                                               GrammarFormat format);
Expected<std::shared_ptr<const grammar::Grammar>> grammar_from_json(const nlohmann::json& json);

// A derivation as nested nodes: {"symbol", "kind": "nonterminal", "rule": <id>, "p", "children": […]}
// and, for terminals, {"symbol", "kind": "terminal", "primitive", "keywords"?}.
nlohmann::json derivation_to_json(const grammar::Grammar& grammar, const grammar::Derivation& derivation);

}  // namespace mpseq::api
