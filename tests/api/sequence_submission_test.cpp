// What a transport takes from a sequence request: "wait" is read and removed, and the deadline is
// capped at the transport's own, whatever the request asked (or left out, or wrote wrongly).
#include "api/sequence_submission.hpp"

#include <gtest/gtest.h>

namespace mpseq::api {
namespace {

using nlohmann::json;

TEST(SequenceSubmission, OnlyAFalseWaitDoesNotWait) {
  EXPECT_TRUE(sequence_waits(json::object()));
  EXPECT_TRUE(sequence_waits(json{{"wait", true}}));
  EXPECT_TRUE(sequence_waits(json{{"wait", "no"}}));
  EXPECT_FALSE(sequence_waits(json{{"wait", false}}));
}

TEST(SequenceSubmission, TheDeadlineIsNeverLongerThanTheTransports) {
  json body = {{"wait", false}, {"seed", 3}, {"options", {{"deadline_ms", 90000}, {"n", 2}}}};
  prepare_sequence_body(body, 30000);
  EXPECT_EQ(body, json({{"seed", 3}, {"options", {{"deadline_ms", 30000}, {"n", 2}}}}));
  body = {{"options", {{"deadline_ms", 500.5}}}};
  prepare_sequence_body(body, 30000);
  EXPECT_EQ(body["options"]["deadline_ms"], 500.5);
  for (json options : {json(nullptr), json::object(), json{{"deadline_ms", "soon"}}}) {
    body = {{"options", options}};
    prepare_sequence_body(body, 30000);
    EXPECT_EQ(body["options"]["deadline_ms"], 30000) << options.dump();
  }
}

TEST(SequenceSubmission, ABodyThatIsNoObjectIsLeftForTheHandler) {
  json body = json::array({1, 2});
  prepare_sequence_body(body, 30000);
  EXPECT_EQ(body, json::array({1, 2}));
}

}  // namespace
}  // namespace mpseq::api
