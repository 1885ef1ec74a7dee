#include "visforce/output.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

#include "visforce/version.hpp"

namespace visforce {
namespace {

nlohmann::ordered_json pair(const Vec2& v) { return {v[0], v[1]}; }

// --- 17 significant digits, fast and exact ---------------------------------------------------
// The text of std::to_chars(general, 17) (that is printf's %.17g), built from the exact value
// m 2^e of the double: N = m 10^k / 2^-e rounded half to even, with 10^16 <= N < 10^17, in
// 192-bit integer arithmetic. This covers 1e-25 <= |v| < 2^52, which is nearly every number of a
// trajectory; everything else (and any case the estimate of the exponent misses) goes to
// std::to_chars. tests/test_output.cpp checks the two agree.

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

void append_number(std::string& out, double v) {
  if (v == 0.0) v = 0.0;  // no "-0" in the file
  // 17 significant digits: every double reads back exactly.
  append_seventeen(out, v);
}

namespace {

// The rows of trajectory.csv into `out`, handing it to `flush` whenever it holds more than `chunk`
// bytes (and once at the end), so that a writer needs only a small buffer.
template <class Flush>
void trajectory_rows(const SimulationResult& r, std::string& out, std::size_t chunk, Flush&& flush) {
  out += kTrajectoryHeader;
  out += '\n';
  for (const LoopSample& s : r.samples) {
    const double row[] = {s.t,      s.q[0],   s.q[1],    s.dq[0],  s.dq[1], s.p_wc[0], s.p_wc[1], s.theta, s.p_wo[0],
                          s.p_wo[1], s.F[0],  s.F[1],    s.f[0],   s.f[1],  s.c[0],    s.c[1],    s.s[0],  s.s[1],
                          s.xi[0],  s.xi[1],  s.u_d[0],  s.u_d[1], s.tau[0], s.tau[1], s.V,       s.uv,    s.z_norm};
    for (std::size_t i = 0; i < std::size(row); ++i) {
      if (i) out += ',';
      append_number(out, row[i]);
    }
    out += '\n';
    if (out.size() > chunk) {
      flush(out);
      out.clear();
    }
  }
  flush(out);
}

// Writes through `write(std::ofstream&)` to a temporary name beside `path`, then renames.
template <class Write>
void write_atomically(const std::filesystem::path& path, Write&& write) {
  const std::filesystem::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    write(out);
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error("cannot write " + tmp.string());
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot rename " + tmp.string() + " to " + path.string());
  }
}

}  // namespace

std::string trajectory_csv(const SimulationResult& r) {
  std::string out;
  out.reserve((r.samples.size() + 1) * 27 * 24);
  trajectory_rows(r, out, static_cast<std::size_t>(-1), [](const std::string&) {});
  return out;
}

void write_trajectory_csv(const std::filesystem::path& path, const SimulationResult& r) {
  // A 64 KiB buffer instead of the whole text: a long run's file never sits in memory whole.
  constexpr std::size_t kChunk = 64 * 1024;
  write_atomically(path, [&](std::ofstream& file) {
    std::string buffer;
    buffer.reserve(kChunk + 27 * 32);
    trajectory_rows(r, buffer, kChunk, [&](const std::string& text) {
      file.write(text.data(), static_cast<std::streamsize>(text.size()));
    });
  });
}

nlohmann::ordered_json run_summary(const Scenario& sc, const ClosedLoop& loop, const SimulationResult& r) {
  using J = nlohmann::ordered_json;
  J j;
  j["scenario"] = sc.name;
  j["status"] = to_string(r.status);
  j["visforce_version"] = kVersion;

  LoopSample fin;
  loop.evaluate(r.final_time, r.final_state, fin);
  j["final"] = {{"t", r.final_time}, {"q", pair(fin.q)}, {"s", pair(fin.s)}, {"xi", pair(fin.xi)}};

  double max_dq = 0, max_tau = 0, min_det = INFINITY, min_Fx = INFINITY, max_rise = 0;
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const LoopSample& s = r.samples[k];
    max_dq = std::max(max_dq, s.dq.cwiseAbs().maxCoeff());
    max_tau = std::max(max_tau, s.tau.cwiseAbs().maxCoeff());
    min_det = std::min(min_det, std::abs(s.det_J));
    min_Fx = std::min(min_Fx, s.F[0]);
    if (k) max_rise = std::max(max_rise, s.V - r.samples[k - 1].V);
  }
  const double V0 = r.samples.empty() ? fin.V : r.samples.front().V;
  const double supply = r.final_state[4], z_energy = r.final_state[5], w_energy = r.final_state[6];
  j["max_abs_dq"] = max_dq;
  j["max_abs_tau"] = max_tau;
  j["min_abs_det_J"] = r.samples.empty() ? J() : J(min_det);
  j["min_Fx"] = r.samples.empty() ? J() : J(min_Fx);
  j["V_initial"] = V0;
  j["V_final"] = fin.V;
  j["V_max_increase"] = max_rise;
  j["supply_integral"] = supply;
  j["passivity_residual"] = fin.V - V0 - supply;
  j["z_energy"] = z_energy;
  j["w_energy"] = w_energy;
  j["empirical_l2_gain"] = w_energy > 0 ? J(std::sqrt(z_energy / w_energy)) : J();
  j["samples"] = r.samples.size();
  j["steps"] = r.steps;
  j["rhs_evaluations"] = r.rhs_evaluations;
  J events = J::array();
  for (const Event& e : r.events) events.push_back({{"t", e.t}, {"kind", e.kind}, {"detail", e.detail}});
  j["events"] = events;
  j["resolved_scenario"] = scenario_to_json(sc);
  return j;
}

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  write_atomically(path, [&](std::ofstream& out) { out.write(content.data(), static_cast<std::streamsize>(content.size())); });
}

}  // namespace visforce
