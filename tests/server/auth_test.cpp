// Bearer-token auth: without a token every request passes; with one, only "Bearer <token>" (the
// scheme in any case, spaces around the token ignored) and nothing near it.
#include "server/http/auth.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <string>

namespace mpseq::server {
namespace {

TEST(TokenAuth, WithoutATokenEveryRequestPasses) {
  const TokenAuth auth("");
  EXPECT_FALSE(auth.configured());
  EXPECT_TRUE(auth.accepts(std::nullopt));
  EXPECT_TRUE(auth.accepts(std::string("Bearer anything")));
}

TEST(TokenAuth, TheTokenPassesInEitherCaseOfTheScheme) {
  const TokenAuth auth("s3cret-token");
  EXPECT_TRUE(auth.configured());
  EXPECT_TRUE(auth.accepts(std::string("Bearer s3cret-token")));
  EXPECT_TRUE(auth.accepts(std::string("bearer s3cret-token")));
  EXPECT_TRUE(auth.accepts(std::string("BEARER   s3cret-token  ")));
}

TEST(TokenAuth, AnythingElseIsRefused) {
  const TokenAuth auth("s3cret-token");
  EXPECT_FALSE(auth.accepts(std::nullopt));
  for (const char* value : {"", "Bearer", "Bearer ", "s3cret-token", "Bearers3cret-token",
                            "Basic s3cret-token", "Bearer s3cret-toke", "Bearer s3cret-token2",
                            "Bearer S3CRET-TOKEN", "Bearer s3cret token", "Token s3cret-token"})
    EXPECT_FALSE(auth.accepts(std::string(value))) << "'" << value << "'";
}

}  // namespace
}  // namespace mpseq::server
