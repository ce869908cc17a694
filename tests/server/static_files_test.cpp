// The web UI's files: "/" and "/tictactoe" name their pages, known extensions get their content
// types and "Cache-Control: no-cache", and nothing outside the root, hidden, oddly named, missing,
// of an unknown kind or too large is served.
#include "server/http/static_files.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/server/http_fixtures.hpp"
#include "support/server/temp_dir.hpp"

namespace mpseq::server {
namespace {

using mpseq::testing::header_of;
using mpseq::testing::TempDir;

class StaticFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_.write("web/index.html", "<h1>index</h1>");
    root_.write("web/tictactoe.html", "<h1>game</h1>");
    root_.write("web/js/app.js", "export const x = 1;");
    root_.write("web/css/site.css", "body {}");
    root_.write("web/img/board.svg", "<svg/>");
    root_.write("web/notes.bin", "binary");
    root_.write("web/.hidden.js", "secret");
    root_.write("web/js/.env.json", "{}");
    root_.write("outside.html", "<h1>outside the root</h1>");
    std::filesystem::create_directories(root_.path() / "web" / "folder.js");
    std::filesystem::create_symlink(root_.path() / "outside.html", root_.path() / "web" / "escape.html");
    std::filesystem::create_symlink(root_.path() / "web" / "index.html", root_.path() / "web" / "alias.html");
  }
  std::optional<HttpResponse> get(const std::string& path) const { return files_.serve(path); }

  TempDir root_;
  StaticFiles files_{[this] {
    std::filesystem::create_directories(root_.path() / "web");
    return (root_.path() / "web").string();
  }()};
};

TEST_F(StaticFilesTest, TheTwoPagesHaveShortPaths) {
  auto index = get("/");
  ASSERT_TRUE(index);
  EXPECT_EQ(index->status, 200);
  EXPECT_EQ(index->body, "<h1>index</h1>");
  EXPECT_EQ(index->content_type, "text/html; charset=utf-8");
  auto game = get("/tictactoe");
  ASSERT_TRUE(game);
  EXPECT_EQ(game->body, "<h1>game</h1>");
  EXPECT_EQ(get("/index.html")->body, "<h1>index</h1>");
}

TEST_F(StaticFilesTest, FilesInSubfoldersComeWithTheirTypeAndNoCache) {
  auto js = get("/js/app.js");
  ASSERT_TRUE(js);
  EXPECT_EQ(js->body, "export const x = 1;");
  EXPECT_EQ(js->content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ(header_of(*js, "Cache-Control"), "no-cache");
  EXPECT_EQ(get("/css/site.css")->content_type, "text/css; charset=utf-8");
  EXPECT_EQ(get("/img/board.svg")->content_type, "image/svg+xml");
}

TEST_F(StaticFilesTest, ContentTypesByExtension) {
  EXPECT_EQ(StaticFiles::content_type_for("a.html"), "text/html; charset=utf-8");
  EXPECT_EQ(StaticFiles::content_type_for("a.mjs"), "text/javascript; charset=utf-8");
  EXPECT_EQ(StaticFiles::content_type_for("a.json"), "application/json");
  EXPECT_EQ(StaticFiles::content_type_for("a.png"), "image/png");
  EXPECT_EQ(StaticFiles::content_type_for("a.woff2"), "font/woff2");
  EXPECT_FALSE(StaticFiles::content_type_for("a.bin"));
  EXPECT_FALSE(StaticFiles::content_type_for("a.HTML"));
  EXPECT_FALSE(StaticFiles::content_type_for("Makefile"));
}

TEST_F(StaticFilesTest, NothingOutsideTheRootIsReached) {
  for (const char* path : {"/../outside.html", "/js/../../outside.html", "/js/../index.html", "/./index.html",
                           "/escape.html", "/%2e%2e/outside.html"})
    EXPECT_FALSE(get(path)) << path;
  // A link that stays inside the root is an ordinary file.
  ASSERT_TRUE(get("/alias.html"));
  EXPECT_EQ(get("/alias.html")->body, "<h1>index</h1>");
}

TEST_F(StaticFilesTest, HiddenAndOddlyNamedPathsAreRefused) {
  for (const std::string& path : std::vector<std::string>{
           "/.hidden.js", "/js/.env.json", "//index.html", "/js//app.js", "/js/", "/js\\app.js", "/c:app.js",
           std::string("/index.html\0.js", 15), "/a\x7f.js", "index.html", ""})
    EXPECT_FALSE(get(path)) << path;
  EXPECT_FALSE(get("/" + std::string(520, 'a') + ".js"));
}

TEST_F(StaticFilesTest, MissingFilesDirectoriesAndUnknownKindsAreNotServed) {
  EXPECT_FALSE(get("/nothing.html"));
  EXPECT_FALSE(get("/folder.js"));
  EXPECT_FALSE(get("/notes.bin"));
  EXPECT_FALSE(get("/js"));
}

TEST_F(StaticFilesTest, FilesOverSixteenMebibytesAreNotServed) {
  const auto big = root_.path() / "web" / "big.json";
  { std::ofstream(big) << "{}"; }
  std::filesystem::resize_file(big, (16u << 20) + 1);  // sparse: no 16 MiB written
  EXPECT_FALSE(get("/big.json"));
  std::filesystem::resize_file(big, 16u << 20);
  ASSERT_TRUE(get("/big.json"));
  EXPECT_EQ(get("/big.json")->body.size(), 16u << 20);
}

TEST(StaticFiles, AMissingRootServesNothing) {
  const StaticFiles files("/nonexistent/mpseq/web");
  EXPECT_FALSE(files.serve("/"));
  EXPECT_FALSE(files.serve("/index.html"));
}

}  // namespace
}  // namespace mpseq::server
