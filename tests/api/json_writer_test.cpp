// api::JsonWriter against nlohmann's dump(): keys and string values of every length around the
// short-string path (one append with the separator) and beyond it, plain, escaped and non-ASCII,
// inside objects and arrays.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/json_writer.hpp"

namespace mpseq::api {
namespace {

using nlohmann::json;

std::vector<std::string> strings() {
  std::vector<std::string> out;
  for (std::size_t n = 0; n <= 100; ++n) {
    std::string s;
    for (std::size_t i = 0; i < n; ++i) s += static_cast<char>('a' + i % 26);
    out.push_back(s);
  }
  out.push_back("with \"quotes\" and \\ backslash");
  out.push_back("tab\there");
  out.push_back("\xc3\xa9t\xc3\xa9");  // UTF-8
  out.push_back("bad \xff\xfe UTF-8");
  out.push_back(std::string(57, 'x') + "\"");  // past the short path, escaped
  out.push_back(std::string("nul\0inside", 10));
  return out;
}

TEST(JsonWriter, KeysAndStringsAreWhatDumpWrites) {
  const auto all = strings();
  JsonWriter w;
  w.begin_array();
  for (const auto& s : all) {
    w.begin_object();
    w.key(s);
    w.value(s);
    w.key("next");
    w.value(1);
    w.end_object();
    w.value(s);
  }
  w.end_array();

  // dump()'s text of each string; the members in the writer's call order.
  const auto quoted = [](const std::string& s) {
    return json(s).dump(-1, ' ', false, json::error_handler_t::replace);
  };
  std::string expected = "[";
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (i > 0) expected += ',';
    expected += "{" + quoted(all[i]) + ":" + quoted(all[i]) + ",\"next\":1}," + quoted(all[i]);
  }
  expected += "]";
  EXPECT_EQ(w.text(), expected);
  // And the text is JSON that reads back to the same strings.
  const json back = json::parse(w.text(), nullptr, false);
  ASSERT_FALSE(back.is_discarded());
  ASSERT_EQ(back.size(), 2 * all.size());
  EXPECT_EQ(back[2 * 10 + 1], all[10]);
  EXPECT_EQ(back[2 * 80 + 1], all[80]);
}

}  // namespace
}  // namespace mpseq::api
