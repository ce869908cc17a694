// `mpseq sequence` through its catalog (server/cli/sequence_command.hpp): the command parses each
// file once and names it in the request by its path; the handler takes that grammar and library
// from the command's catalog rather than parsing them again; the answer is the bytes the same
// request with its grammar and library inline gets; a bad library is located in its file.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/grammar_json.hpp"
#include "api/json_body.hpp"
#include "api/sequence_json.hpp"
#include "server/cli/cli_io.hpp"
#include "server/cli/sequence_command.hpp"
#include "support/api/sequence_answer.hpp"
#include "support/server/temp_dir.hpp"

namespace mpseq::cli {
namespace {

using nlohmann::json;

const std::string kExamples = std::string(MPSEQ_SOURCE_DIR) + "/examples/tictactoe/";

// Forwards to the command's catalog and counts the lookups.
class CountingCatalog : public api::Catalog {
 public:
  explicit CountingCatalog(const api::Catalog& inner) : inner_(inner) {}
  Expected<std::shared_ptr<const grammar::Grammar>> grammar(std::string_view id_or_name) const override {
    ++grammars;
    return inner_.grammar(id_or_name);
  }
  Expected<std::shared_ptr<const primitives::Library>> library(std::string_view id_or_name) const override {
    ++libraries;
    return inner_.library(id_or_name);
  }
  mutable int grammars = 0, libraries = 0;

 private:
  const api::Catalog& inner_;
};

SequenceArgs example_args(const std::string& request) {
  SequenceArgs args;
  args.grammar = kExamples + "grammar.txt";
  args.library = kExamples + "library.json";
  args.request = kExamples + "requests/" + request;
  return args;
}

// What the command's request was with its files written in: the grammar's text, the library's JSON.
json with_files_inline(json body, const SequenceArgs& args) {
  body["grammar"] = *read_input_file(args.grammar);
  body["library"] = *api::parse_json_body(*read_input_file(args.library));
  return body;
}

TEST(SequenceCommand, TheHandlerTakesTheGrammarAndLibraryTheCommandParsed) {
  const SequenceArgs args = example_args("stone4_field2.json");
  auto files = read_sequence_files(args);
  ASSERT_TRUE(files) << files.error().message;
  EXPECT_EQ(files->body["grammar"], args.grammar) << "named by its path, not its text";
  EXPECT_EQ(files->body["library"], args.library);

  CountingCatalog counting(files->catalog);
  auto resolved = api::sequence_request_from_json(files->body, api::Context{&counting});
  ASSERT_TRUE(resolved) << resolved.error().message;
  // The very objects the command parsed: a second parse would be other objects.
  EXPECT_EQ(resolved->grammar, *files->catalog.grammar(args.grammar));
  EXPECT_EQ(resolved->library, *files->catalog.library(args.library));
  EXPECT_EQ(counting.grammars, 1);
  EXPECT_EQ(counting.libraries, 1);

  counting.grammars = counting.libraries = 0;
  const api::Response answer = answer_sequence_files(files->body, counting);
  EXPECT_EQ(answer.status, 200) << answer.body;
  EXPECT_EQ(counting.grammars, 1) << "the command answers through its catalog";
  EXPECT_EQ(counting.libraries, 1);
}

TEST(SequenceCommand, AnswersTheBytesOfTheSameRequestWithItsFilesInline) {
  for (const char* request :
       {"stone0_field6.json", "stone1_field4_most_probable.json", "stone3_field4_top_k.json",
        "stone4_field2.json", "unsolvable_stone_off_table.json"}) {
    SequenceArgs args = example_args(request);
    args.include = {"terminals", "steps", "trajectory", "weights", "tree"};
    auto files = read_sequence_files(args);
    ASSERT_TRUE(files) << files.error().message;
    files->body["options"]["report_elapsed"] = false;  // the one member that differs between runs
    const api::Response named = answer_sequence_files(files->body, files->catalog);
    const api::Response inline_ =
        testing::answer_sequence_body(with_files_inline(files->body, args), api::Context{});
    EXPECT_EQ(named.status, 200) << named.body;
    EXPECT_EQ(inline_.status, 200) << inline_.body;
    EXPECT_EQ(named.body, inline_.body) << request;
  }
}

TEST(SequenceCommand, AJsonGrammarFileIsTheSameGrammar) {
  testing::TempDir dir;
  SequenceArgs args = example_args("stone4_field2.json");
  auto spec = api::read_grammar_spec(*read_input_file(args.grammar), api::GrammarFormat::automatic, nullptr);
  ASSERT_TRUE(spec);
  const std::string notation = args.grammar;
  args.grammar = dir.write("grammar.json", api::grammar_to_json(*spec).dump()).string();
  auto from_json = read_sequence_files(args);
  args.grammar = notation;
  auto from_notation = read_sequence_files(args);
  ASSERT_TRUE(from_json && from_notation);
  from_json->body["options"]["report_elapsed"] = false;
  from_notation->body["options"]["report_elapsed"] = false;
  EXPECT_EQ(answer_sequence_files(from_json->body, from_json->catalog).body,
            answer_sequence_files(from_notation->body, from_notation->catalog).body);
}

TEST(SequenceCommand, AFileProblemIsLocatedInTheFile) {
  testing::TempDir dir;
  SequenceArgs args = example_args("stone4_field2.json");
  args.library =
      dir.write("library.json", R"({"name": "x", "dims": ["x"], "primitives": {"a": {}}})").string();
  auto bad_library = read_sequence_files(args);
  ASSERT_FALSE(bad_library);
  ASSERT_FALSE(bad_library.error().problems.empty());
  EXPECT_EQ(bad_library.error().problems.front().where.rfind(args.library + "#/primitives/a", 0), 0u)
      << bad_library.error().problems.front().where;

  args = example_args("stone4_field2.json");
  args.grammar = dir.write("bad.grammar", "START -> MOVE (1.00)\nMOVE -> pick_near (0.5\n").string();
  auto bad_grammar = read_sequence_files(args);
  ASSERT_FALSE(bad_grammar);
  ASSERT_FALSE(bad_grammar.error().problems.empty());
  EXPECT_EQ(bad_grammar.error().problems.front().where, args.grammar + ":2:19");
}

}  // namespace
}  // namespace mpseq::cli
