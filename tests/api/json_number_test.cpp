// api::append_json_number (digits from fmt's dragonbox) against the std::to_chars code it replaced:
// the same bytes for every double tried, and text that strtod reads back to the same bits.
#include <gtest/gtest.h>

#include <bit>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "api/json_writer.hpp"
#include "engine/core/random.hpp"

namespace mpseq::api {
namespace {

// The writer before fmt, unchanged: std::to_chars's shortest text, ".0" after an integral value
// unless its scientific form is shorter, null for NaN and ±inf.
std::string reference(double d) {
  if (!std::isfinite(d)) return "null";
  char buf[32];
  const char* end = std::to_chars(buf, buf + sizeof buf, d).ptr;
  const std::string text(buf, static_cast<std::size_t>(end - buf));
  if (text.find_first_of(".e") != std::string::npos) return text;
  char sci[32];
  const char* sci_end = std::to_chars(sci, sci + sizeof sci, d, std::chars_format::scientific).ptr;
  if (sci_end - sci < end - buf + 2) return std::string(sci, static_cast<std::size_t>(sci_end - sci));
  return text + ".0";
}

std::string formatted(double d) {
  std::string out;
  append_json_number(out, d);
  return out;
}

double from_bits(std::uint64_t bits) {
  return std::bit_cast<double>(bits);
}

// Every double checked is compared with reference() and parsed back; the first few differences are
// reported with their bit patterns, not two million failures.
class Checker {
 public:
  void check(double d) {
    ++checked_;
    const std::string got = formatted(d);
    const std::string want = reference(d);
    if (got != want) {
      fail(d, "writes \"" + got + "\", std::to_chars code \"" + want + "\"");
      return;
    }
    if (!std::isfinite(d)) return;
    const double back = std::strtod(got.c_str(), nullptr);
    if (std::bit_cast<std::uint64_t>(back) != std::bit_cast<std::uint64_t>(d))
      fail(d, "\"" + got + "\" reads back as another double");
  }
  ::testing::AssertionResult result() const {
    if (failures_ == 0) return ::testing::AssertionSuccess() << checked_ << " doubles";
    return ::testing::AssertionFailure() << failures_ << " of " << checked_ << " doubles differ:\n"
                                         << report_;
  }
  long checked() const { return checked_; }

 private:
  void fail(double d, const std::string& what) {
    if (++failures_ > 10) return;
    char bits[24];
    *std::to_chars(bits, bits + sizeof bits, std::bit_cast<std::uint64_t>(d), 16).ptr = '\0';
    report_ += "  0x" + std::string(bits) + ": " + what + "\n";
  }

  long checked_ = 0;
  long failures_ = 0;
  std::string report_;
};

TEST(JsonNumber, ReadableCases) {
  EXPECT_EQ(formatted(0.0), "0.0");
  EXPECT_EQ(formatted(-0.0), "-0.0");
  EXPECT_EQ(formatted(1.0), "1.0");
  EXPECT_EQ(formatted(-2.0), "-2.0");
  EXPECT_EQ(formatted(0.1), "0.1");
  EXPECT_EQ(formatted(-12.375), "-12.375");
  EXPECT_EQ(formatted(100.0), "100.0");   // "1e+02" is as long: fixed
  EXPECT_EQ(formatted(1000.0), "1e+03");  // shorter than "1000.0"
  EXPECT_EQ(formatted(1234567.0), "1234567.0");
  EXPECT_EQ(formatted(0.001), "0.001");
  EXPECT_EQ(formatted(0.0001), "1e-04");
  EXPECT_EQ(formatted(0.00012), "0.00012");
  EXPECT_EQ(formatted(0.000012), "1.2e-05");
  EXPECT_EQ(formatted(0x1p60), "1152921504606846976.0");  // exact, not the shortest 1152921504606847
  EXPECT_EQ(formatted(1e22), "1e+22");
  EXPECT_EQ(formatted(1e100), "1e+100");
  EXPECT_EQ(formatted(-1.5e-300), "-1.5e-300");
  EXPECT_EQ(formatted(5e-324), "5e-324");
  EXPECT_EQ(formatted(DBL_MAX), "1.7976931348623157e+308");
  EXPECT_EQ(formatted(-DBL_MIN), "-2.2250738585072014e-308");
  EXPECT_EQ(formatted(0.30000000000000004), "0.30000000000000004");
}

TEST(JsonNumber, NonFiniteIsNull) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(formatted(inf), "null");
  EXPECT_EQ(formatted(-inf), "null");
  EXPECT_EQ(formatted(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(formatted(-std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(formatted(std::numeric_limits<double>::signaling_NaN()), "null");
  EXPECT_EQ(formatted(from_bits(0x7ff0000000000001)), "null");
  EXPECT_EQ(formatted(from_bits(0xffffffffffffffff)), "null");
  std::string out = "[";
  append_json_number(out, inf);
  EXPECT_EQ(out, "[null");  // appended, nothing else touched
}

// Bit patterns uniform over the 64 bits: every exponent equally often, subnormals and the largest
// magnitudes included.
TEST(JsonNumber, RandomBitPatternsMatchToChars) {
  Checker checker;
  std::uint64_t state = 0x6a736f6e6e756d;  // fixed seed
  while (checker.checked() < 2'100'000) {
    const double d = from_bits(splitmix64(state));
    if (std::isfinite(d)) checker.check(d);
  }
  EXPECT_TRUE(checker.result());
}

TEST(JsonNumber, RandomInTenMatchToChars) {
  Checker checker;
  Random rng(11);
  for (int i = 0; i < 300'000; ++i) checker.check(20 * rng.uniform() - 10);
  // Trajectory-like: 53 random bits in [-1, 1], then rounded to fewer digits as measured values are.
  for (int i = 0; i < 100'000; ++i) {
    const double u = 2 * rng.uniform() - 1;
    checker.check(u);
    checker.check(std::round(u * 1e4) / 1e4);
  }
  EXPECT_TRUE(checker.result());
}

// Where fixed turns into scientific depends on the number of digits and the exponent: every digit
// count 1..17 at every decimal exponent around the switches (-10..25) and near both ends.
TEST(JsonNumber, EveryDigitCountAtEveryExponent) {
  Checker checker;
  Random rng(5);
  for (int digits = 1; digits <= 17; ++digits)
    for (int exponent = -330; exponent <= 310; ++exponent) {
      const int draws = exponent >= -10 && exponent <= 25 ? 200 : 3;
      for (int k = 0; k < draws; ++k) {
        std::string text(1, static_cast<char>('1' + rng.below(9)));
        for (int i = 1; i < digits; ++i) text += static_cast<char>('0' + rng.below(10));
        text += "e" + std::to_string(exponent - digits + 1);
        const double d = std::strtod(text.c_str(), nullptr);
        if (std::isfinite(d)) checker.check(k % 2 ? -d : d);
      }
    }
  EXPECT_TRUE(checker.result());
}

TEST(JsonNumber, Integers) {
  Checker checker;
  for (int i = -100'000; i <= 100'000; ++i) checker.check(i);
  constexpr double two53 = 0x1p53;
  for (int k = -2000; k <= 2000; ++k) {
    checker.check(two53 + k);
    checker.check(-(two53 + k));
  }
  Random rng(3);
  for (int i = 0; i < 100'000; ++i) {
    checker.check(static_cast<double>(rng.next_u64() >> 11));             // below 2^53
    checker.check(static_cast<double>(rng.next_u64() >> rng.below(11)));  // 2^53 to 2^64
    checker.check(
        std::ldexp(static_cast<double>(rng.next_u64() >> 11), 11 + static_cast<int>(rng.below(40))));
  }
  // 10^k and its neighbours, across where to_chars's fixed form ends (10^22 is the last exact one).
  for (int k = 0; k <= 30; ++k) {
    const double p = std::strtod(("1e" + std::to_string(k)).c_str(), nullptr);
    double d = p;
    for (int step = 0; step < 50; ++step) d = std::nextafter(d, 0.0);
    for (int step = 0; step < 100; ++step, d = std::nextafter(d, HUGE_VAL)) checker.check(d);
  }
  for (const double d :
       {0x1p63, 0x1p64, 0x1p64 - 2048, 0x1p64 + 4096, 0x1p66, 1e19, 1e20, 9.999999999999999e19})
    checker.check(d);
  EXPECT_TRUE(checker.result());
}

TEST(JsonNumber, PowersOfTen) {
  Checker checker;
  for (int k = -324; k <= 308; ++k) {
    const double p = std::strtod(("1e" + std::to_string(k)).c_str(), nullptr);
    for (const double d : {p, std::nextafter(p, 0.0), std::nextafter(p, HUGE_VAL), -p}) checker.check(d);
  }
  EXPECT_TRUE(checker.result());
  EXPECT_GE(checker.checked(), 4 * 633);
}

TEST(JsonNumber, Subnormals) {
  Checker checker;
  for (std::uint64_t bits = 1; bits <= 100'000; ++bits) {
    checker.check(from_bits(bits));
    checker.check(-from_bits(bits));
  }
  for (std::uint64_t bits = 0x000fffffffffffff; bits > 0x000fffffffffffff - 10'000; --bits)
    checker.check(from_bits(bits));
  std::uint64_t state = 99;
  for (int i = 0; i < 200'000; ++i) checker.check(from_bits(splitmix64(state) & 0x800fffffffffffff));
  EXPECT_TRUE(checker.result());
}

TEST(JsonNumber, Extremes) {
  Checker checker;
  for (const double d : {0.0, -0.0, DBL_MAX, -DBL_MAX, DBL_MIN, -DBL_MIN, DBL_TRUE_MIN, -DBL_TRUE_MIN,
                         DBL_EPSILON, 1.0 - DBL_EPSILON / 2, std::nextafter(DBL_MAX, 0.0),
                         std::nextafter(DBL_MIN, 0.0), std::nextafter(DBL_MIN, 1.0)})
    checker.check(d);
  EXPECT_TRUE(checker.result());
}

// Arrays are written in place in one piece; each number must read as append_json_number writes it
// alone, whatever its neighbours (lengths from 1 to 24 bytes side by side, non-finite ones).
TEST(JsonNumber, ArraysAreTheNumbersJoined) {
  Random rng(17);
  std::vector<double> values;
  for (int i = 0; i < 4000; ++i) {
    switch (i % 8) {
      case 0:
        values.push_back(from_bits(rng.next_u64()));
        break;
      case 1:
        values.push_back(std::round(rng.uniform() * 1000));
        break;
      case 2:
        values.push_back(-1.2345678901234567e-308);
        break;
      case 3:
        values.push_back(std::numeric_limits<double>::quiet_NaN());
        break;
      default:
        values.push_back(2 * rng.uniform() - 1);
    }
  }
  for (const std::size_t n :
       {std::size_t{0}, std::size_t{1}, std::size_t{2}, std::size_t{50}, values.size()}) {
    std::string want = "prefix[";
    for (std::size_t i = 0; i < n; ++i) {
      if (i > 0) want += ',';
      append_json_number(want, values[i]);
    }
    want += ']';
    std::string got = "prefix";
    append_json_numbers(got, values.data(), n);
    EXPECT_EQ(got, want) << n << " numbers";
  }
}

TEST(JsonNumber, WriterNumbersTakeTheirPlaceAmongValues) {
  const double v[] = {0.5, -0.0, 1e22, std::numeric_limits<double>::infinity()};
  JsonWriter w;
  w.begin_object();
  w.key("a");
  w.numbers(v, 4);
  w.key("b");
  w.begin_array();
  w.value(1);
  w.numbers(v, 0);
  w.numbers(v, 1);
  w.end_array();
  w.end_object();
  EXPECT_EQ(w.text(), R"({"a":[0.5,-0.0,1e+22,null],"b":[1,[],[0.5]]})");
}

}  // namespace
}  // namespace mpseq::api
