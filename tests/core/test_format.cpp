// Numbers as text: the exact printer prints with 17 significant digits, exactly as std::to_chars(general,
// 17) (printf's %.17g) prints them, whatever path append_exact takes; the short printer is printf's %.<n>g.
#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include "core/format.hpp"

namespace {

std::string reference(double v) {
  if (v == 0.0) v = 0.0;
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  return std::string(buf, r.ptr);
}

std::string printed(double v) {
  std::string s;
  visforce::append_exact(s, v);
  return s;
}

// Compares the two on `v` and -v; returns the number of mismatches (each one is reported).
int compare(double v) {
  int bad = 0;
  for (const double x : {v, -v}) {
    const std::string a = printed(x), b = reference(x);
    if (a != b) {
      ADD_FAILURE() << "append_exact printed " << a << " where %.17g gives " << b;
      ++bad;
    }
  }
  return bad;
}

TEST(Format, SpecialValues) {
  EXPECT_EQ(printed(0.0), "0");
  EXPECT_EQ(printed(-0.0), "0");  // no "-0" in a file
  EXPECT_EQ(printed(1.0), "1");
  EXPECT_EQ(printed(0.1), "0.10000000000000001");
  EXPECT_EQ(printed(-18.0), "-18");
  EXPECT_EQ(printed(1e-5), "1.0000000000000001e-05");
  EXPECT_EQ(printed(123456789012345678.0), "1.2345678901234568e+17");
  for (const double v : {5e-324, 2.2250738585072014e-308, 1.7976931348623157e308, 1e16, 1e17, 9007199254740992.0,
                         9007199254740993.0, 0.0001, 0.001, 0.00009999999999999999, 99999999999999999.0, 0.5,
                         1.5707963267948966, 3.141592653589793, 1e-25, 1e-26}) {
    compare(v);
  }
}

// Random doubles of every magnitude a run prints, including the exact binary fractions M 2^-t
// whose decimal expansions end within a few digits of the 17th, where ties to even happen.
TEST(Format, AgreesWithToCharsOnMillionsOfValues) {
  std::mt19937_64 gen(20261212);
  int bad = 0;
  for (int i = 0; i < 400000 && bad < 20; ++i) {
    // Any bit pattern that is a finite double.
    const double raw = std::bit_cast<double>(gen());
    if (std::isfinite(raw)) bad += compare(raw);
    // A mantissa times a power of ten between 1e-30 and 1e18.
    const double mant = 1.0 + static_cast<double>(gen() >> 11) * 0x1p-53;
    const int p10 = static_cast<int>(gen() % 49) - 30;
    bad += compare(mant * std::pow(10.0, p10));
    // An odd integer of 1 to 53 bits over a small power of two: short exact decimal expansions.
    const int bits = 1 + static_cast<int>(gen() % 53);
    const std::uint64_t M = (gen() >> (64 - bits)) | 1U;
    bad += compare(std::ldexp(static_cast<double>(M), -static_cast<int>(gen() % 80)));
    // Neighbours of powers of ten, where the exponent's estimate is off by one.
    const double ten = std::pow(10.0, static_cast<int>(gen() % 44) - 26);
    bad += compare(std::nextafter(ten, 0.0));
    bad += compare(ten);
    bad += compare(std::nextafter(ten, 1e300));
  }
  EXPECT_EQ(bad, 0);
}

}  // namespace

TEST(Format, ShortAndShortest) {
  // format_short is printf's %.<n>g; format_shortest the shortest text that reads back exactly.
  EXPECT_EQ(visforce::format_short(0.123456789), "0.123457");
  EXPECT_EQ(visforce::format_short(2.0 / 3.0, 4), "0.6667");
  EXPECT_EQ(visforce::format_short(1234567.0, 3), "1.23e+06");
  EXPECT_EQ(visforce::format_shortest(0.1), "0.1");
  EXPECT_EQ(visforce::format_shortest(std::numeric_limits<double>::denorm_min()), "5e-324");
  EXPECT_EQ(visforce::format_exact(-0.0), "0");
}
