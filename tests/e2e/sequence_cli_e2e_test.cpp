// `mpseq sequence`, the CLI over the sequence handler: --include and the trajectory flags give the
// answer the same request with "include" and options.trajectory gets, and bad values exit 1 with
// their pointer.
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "server_process.hpp"

namespace mpseq::e2e {
namespace {

using nlohmann::json;

std::string files() {
  const auto examples = source_dir() + "/examples/tictactoe/";
  return "--grammar " + examples + "grammar.txt --library " + examples + "library.json --request " +
         examples + "requests/stone4_field2.json";
}

TEST(SequenceCliTest, IncludeAndTrajectoryFlagsShapeTheAnswer) {
  const auto lean = run_cli("sequence " + files() + " --include terminals,weights");
  ASSERT_EQ(lean.status, 0) << lean.output;
  const json seq = json::parse(lean.output)["sequences"][0];
  EXPECT_TRUE(seq.contains("terminals"));
  EXPECT_FALSE(seq.contains("tree"));
  EXPECT_EQ(seq["steps"][0]["weights"]["mean"].size(), 60u);
  EXPECT_FALSE(seq["steps"][0].contains("trajectory"));

  const auto ticks =
      run_cli("sequence " + files() + " --include trajectory --duration 0.02 --rate 100 --mean-only");
  ASSERT_EQ(ticks.status, 0) << ticks.output;
  const json t = json::parse(ticks.output)["sequences"][0]["steps"][0]["trajectory"];
  EXPECT_EQ(t["time"], json({0.0, 0.01, 0.02}));
  EXPECT_EQ(t["phase"], json({0.0, 0.5, 1.0}));
  EXPECT_FALSE(t.contains("std"));

  const auto phases = run_cli("sequence " + files() + " --include trajectory --trajectory-phases 0.25,0.75");
  ASSERT_EQ(phases.status, 0) << phases.output;
  const json p = json::parse(phases.output)["sequences"][0]["steps"][1]["trajectory"];
  EXPECT_EQ(p["phase"], json({0.25, 0.75}));
  EXPECT_TRUE(p.contains("std"));
}

TEST(SequenceCliTest, BadFlagsExitOneWithTheirPointer) {
  const auto part = run_cli("sequence " + files() + " --include terminals,everything");
  EXPECT_EQ(part.status, 1);
  EXPECT_NE(part.output.find("/include/1"), std::string::npos) << part.output;
  const auto phase = run_cli("sequence " + files() + " --trajectory-phases 0,2");
  EXPECT_EQ(phase.status, 1);
  EXPECT_NE(phase.output.find("/options/trajectory/phases/1"), std::string::npos) << phase.output;
  const auto rate = run_cli("sequence " + files() + " --duration 1");
  EXPECT_EQ(rate.status, 1);
  EXPECT_NE(rate.output.find("duration and rate go together"), std::string::npos) << rate.output;
}

}  // namespace
}  // namespace mpseq::e2e
