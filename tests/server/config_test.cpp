// Server configuration defaults that the load behaviour depends on (server/config.cpp).
#include <gtest/gtest.h>

#include "server/config.hpp"

namespace mpseq::server {
namespace {

ServerConfig finalized(ServerConfig c) {
  auto done = finalize(c);
  EXPECT_TRUE(done.has_value());
  return c;
}

TEST(ServerConfig, QueueCarriesHalfTheConnectionThreadsByDefault) {
  ServerConfig c;
  c.threads = 2;
  c.http_threads = 64;
  EXPECT_EQ(finalized(c).queue, 32) << "32 keep-alive clients must fit in running + waiting";
  c.threads = 16;
  EXPECT_EQ(finalized(c).queue, 64) << "never below 4 x threads";
  c.queue = 3;
  EXPECT_EQ(finalized(c).queue, 3) << "an explicit --queue is kept";
}

TEST(ServerConfig, ThreadsDefaultToTheCores) {
  ServerConfig c;
  EXPECT_GE(finalized(c).threads, 1);
}

}  // namespace
}  // namespace mpseq::server
