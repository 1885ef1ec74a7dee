#include "core/format.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstdio>

namespace visforce {
namespace {

// --- 17 significant digits, fast and exact ---------------------------------------------------
// The text of std::to_chars(general, 17) (that is printf's %.17g), built from the exact value
// m 2^e of the double: N = m 10^k / 2^-e rounded half to even, with 10^16 <= N < 10^17, in
// 192-bit integer arithmetic. This covers 1e-25 <= |v| < 2^52, which is nearly every number of a
// trajectory; everything else (and any case the estimate of the exponent misses) goes to
// std::to_chars. tests/core/test_format.cpp checks the two agree.

using U192 = std::array<std::uint64_t, 4>;  // little-endian limbs; the fourth stays 0
__extension__ using U128 = unsigned __int128;

constexpr std::uint64_t kPow10[] = {1ULL,
                                    10ULL,
                                    100ULL,
                                    1000ULL,
                                    10000ULL,
                                    100000ULL,
                                    1000000ULL,
                                    10000000ULL,
                                    100000000ULL,
                                    1000000000ULL,
                                    10000000000ULL,
                                    100000000000ULL,
                                    1000000000000ULL,
                                    10000000000000ULL,
                                    100000000000000ULL,
                                    1000000000000000ULL,
                                    10000000000000000ULL,
                                    100000000000000000ULL,
                                    1000000000000000000ULL,
                                    10000000000000000000ULL};

// m 10^k for k <= 57 (three factors of at most 10^19), m < 2^53.
U192 times_pow10(std::uint64_t m, int k) {
  U192 p{m, 0, 0, 0};
  while (k > 0) {
    const int step = std::min(k, 19);
    const std::uint64_t f = kPow10[step];
    U128 carry = 0;
    for (int i = 0; i < 3; ++i) {
      const U128 t = static_cast<U128>(p[i]) * f + carry;
      p[i] = static_cast<std::uint64_t>(t);
      carry = t >> 64;
    }
    if (carry != 0) p[3] = 1;  // overflow: the caller falls back
    k -= step;
  }
  return p;
}

bool bit(const U192& p, int i) { return (p[i / 64] >> (i % 64)) & 1U; }

// floor(p / 2^s) when it fits in 64 bits (0 < s < 192), and whether the rest is above, at or
// below one half.
bool shift_round(const U192& p, int s, std::uint64_t& q, int& rest) {
  const int w = s / 64, b = s % 64;
  for (int j = w + 2; j < 4; ++j) {
    if (j < 4 && p[j] != 0) return false;
  }
  if (b != 0 && w + 1 < 4 && (p[w + 1] >> b) != 0) return false;
  if (b == 0 && w + 1 < 4 && p[w + 1] != 0) return false;
  q = (p[w] >> b) | (b != 0 && w + 1 < 4 ? p[w + 1] << (64 - b) : 0);
  const bool half = bit(p, s - 1);
  bool sticky = false;
  const int h = s - 1;
  for (int j = 0; j < h / 64; ++j) sticky = sticky || p[j] != 0;
  if (h % 64 != 0) sticky = sticky || (p[h / 64] & ((std::uint64_t{1} << (h % 64)) - 1)) != 0;
  rest = !half ? -1 : (sticky ? 1 : 0);
  return true;
}

// The 17 digits of |v| and the decimal exponent X of the rounded value; false to fall back.
bool seventeen_digits(double v, char digits[17], int& X) {
  const auto bits = std::bit_cast<std::uint64_t>(v);
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  if (biased == 0 || biased == 0x7ff) return false;  // subnormal, inf, nan
  const std::uint64_t m = (bits & ((std::uint64_t{1} << 52) - 1)) | (std::uint64_t{1} << 52);
  const int s = 1075 - biased;  // v = m 2^-s
  if (s <= 0) return false;
  // floor(log10 |v|) is floor(e2 log10 2) or one more, for |v| in [2^e2, 2^(e2+1)); a miss by one
  // is corrected below.
  int E = ((biased - 1023) * 1262611) >> 22;
  for (int attempt = 0; attempt < 3; ++attempt) {
    const int k = 16 - E;
    if (k < 0 || k > 57 || s >= 191) return false;
    const U192 p = times_pow10(m, k);
    if (p[3] != 0) return false;
    std::uint64_t q = 0;
    int rest = 0;
    if (!shift_round(p, s, q, rest)) return false;
    if (q < kPow10[16]) {
      --E;
      continue;
    }
    if (q >= kPow10[17]) {
      ++E;
      continue;
    }
    if (rest > 0 || (rest == 0 && (q & 1U))) ++q;
    X = E;
    if (q == kPow10[17]) {
      q = kPow10[16];
      ++X;
    }
    for (int i = 16; i >= 0; --i) {
      digits[i] = static_cast<char>('0' + q % 10);
      q /= 10;
    }
    return true;
  }
  return false;
}

void append_seventeen(std::string& out, double v) {
  char d[17];
  int X = 0;
  if (!seventeen_digits(v, d, X)) {
    char buf[32];
    const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
    out.append(buf, res.ptr);
    return;
  }
  int n = 17;  // significant digits left once the trailing zeros go, as %g does
  while (n > 1 && d[n - 1] == '0') --n;
  char buf[40];
  char* o = buf;
  if (v < 0) *o++ = '-';
  if (X >= -4 && X < 17) {
    if (X >= 0) {
      for (int i = 0; i <= X; ++i) *o++ = i < n ? d[i] : '0';
      if (n > X + 1) {
        *o++ = '.';
        for (int i = X + 1; i < n; ++i) *o++ = d[i];
      }
    } else {
      *o++ = '0';
      *o++ = '.';
      for (int i = 0; i < -X - 1; ++i) *o++ = '0';
      for (int i = 0; i < n; ++i) *o++ = d[i];
    }
  } else {
    *o++ = d[0];
    if (n > 1) {
      *o++ = '.';
      for (int i = 1; i < n; ++i) *o++ = d[i];
    }
    *o++ = 'e';
    *o++ = X < 0 ? '-' : '+';
    const int a = X < 0 ? -X : X;
    if (a >= 100) *o++ = static_cast<char>('0' + a / 100);
    *o++ = static_cast<char>('0' + (a / 10) % 10);
    *o++ = static_cast<char>('0' + a % 10);
  }
  out.append(buf, o);
}

}  // namespace

void append_exact(std::string& out, double v) {
  if (v == 0.0) v = 0.0;  // no "-0" in a file
  append_seventeen(out, v);
}

std::string format_exact(double v) {
  std::string out;
  append_exact(out, v);
  return out;
}

std::string format_shortest(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string format_short(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}


}  // namespace visforce
