#pragma once
// The shared fixture of the end-to-end suites: one real `mpseq serve` per test suite, with the
// tic-tac-toe example preloaded on a data directory of its own, stopped (and the directory removed)
// when the suite ends. A suite derives from ExampleServerTest<Tag> to get its own server.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <httplib.h>

#include "server_process.hpp"

namespace mpseq::e2e {

template <class Tag>
class ExampleServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_dir_ = new std::string(make_temp_dir(Tag::kPrefix));
    server_ =
        new ServerProcess(*data_dir_, {"--preload", source_dir() + "/examples/tictactoe", "--threads", "2"});
    ASSERT_TRUE(server_->wait_ready()) << server_->log();
  }
  static void TearDownTestSuite() {
    EXPECT_EQ(server_->terminate(), 0) << server_->log();
    delete server_;
    std::filesystem::remove_all(*data_dir_);
    delete data_dir_;
  }
  httplib::Client client(int read_timeout_seconds = 30) const {
    httplib::Client c("127.0.0.1", server_->port());
    c.set_read_timeout(read_timeout_seconds, 0);
    return c;
  }
  static inline ServerProcess* server_ = nullptr;
  static inline std::string* data_dir_ = nullptr;
};

}  // namespace mpseq::e2e
