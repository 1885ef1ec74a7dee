#pragma once
// The monodromy of a sampled loop linearised at its equilibrium, for the two-link arm's
// linearisation (fixed sizes: δq, δq̇ ∈ R², τ ∈ R²) and a chain's (n joints, dynamic sizes): one
// schedule of ticks, captures and readings (docs/margins.md), the exact map of the linear periodic
// system over one period of the sampling pattern. A linearisation provides A, B, C_c, C_F, G_x, G_F,
// G_c and an optional `observer` with parameters, C_m, G_p, G_v, as SampledLinearisation does.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <map>
#include <numbers>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <unsupported/Eigen/MatrixFunctions>

#include "analysis/at_rest.hpp"
#include "visforce/analysis/margins.hpp"

namespace visforce::analysis_detail {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The frame in use at t_k: the newest j (any integer: the steady pattern has frames from earlier
// periods) with t_j + latency <= t_k + tolerance, by the sampled controller's own comparison.
inline long frame_in_use(double t_k, double rate, double latency) {
  const double tol = kScheduleTolerance;
  auto j = static_cast<long>(std::floor((t_k - latency) * rate));
  while (static_cast<double>(j + 1) / rate + latency <= t_k + tol) ++j;
  while (static_cast<double>(j) / rate + latency > t_k + tol) --j;
  return j;
}

// exp([[A, B], [0, 0]] Δ): the plant's exact step under a held torque, x ← A_d x + B_d τ. NX, NU: the
// state's and the torque's sizes (Eigen::Dynamic for a chain).
template <int NX, int NU>
struct Step {
  Eigen::Matrix<double, NX, NX> Ad;
  Eigen::Matrix<double, NX, NU> Bd;
};

template <int NX, int NU>
class StepCache {
 public:
  static constexpr int kAugmented = (NX == Eigen::Dynamic || NU == Eigen::Dynamic) ? Eigen::Dynamic : NX + NU;
  StepCache(const Eigen::Matrix<double, NX, NX>& A, const Eigen::Matrix<double, NX, NU>& B) : A_(A), B_(B) {}
  const Step<NX, NU>& at(double dt) {
    // Intervals of the same length differ only by the rounding of their ends.
    const long long key = std::llround(dt * 1e13);
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    const Eigen::Index nx = A_.rows(), nu = B_.cols();
    Eigen::Matrix<double, kAugmented, kAugmented> M = Eigen::Matrix<double, kAugmented, kAugmented>::Zero(nx + nu, nx + nu);
    M.topLeftCorner(nx, nx) = A_ * dt;
    M.topRightCorner(nx, nu) = B_ * dt;
    const Eigen::Matrix<double, kAugmented, kAugmented> E = M.exp();
    return cache_.emplace(key, Step<NX, NU>{E.topLeftCorner(nx, nx), E.topRightCorner(nx, nu)}).first->second;
  }

 private:
  Eigen::Matrix<double, NX, NX> A_;
  Eigen::Matrix<double, NX, NU> B_;
  std::map<long long, Step<NX, NU>> cache_;
};

// Eigenvalues by decreasing modulus, the larger imaginary part first between equal moduli.
inline std::vector<std::complex<double>> by_modulus(const Eigen::MatrixXd& Phi) {
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(Phi, false);
  std::vector<std::complex<double>> out(solver.eigenvalues().begin(), solver.eigenvalues().end());
  std::sort(out.begin(), out.end(), [](auto a, auto b) {
    return std::abs(a) > std::abs(b) || (std::abs(a) == std::abs(b) && a.imag() > b.imag());
  });
  return out;
}

/// Φ over one period of `s`: its state at a tick where a capture also happens (margins.hpp's
/// Monodromy). Its eigenvalues, ρ and decay rate are left to the caller.
template <class Lin>
Monodromy monodromy_of(const Lin& L, const SensingOptions& s) {
  constexpr int NX = std::decay_t<decltype(L.A)>::RowsAtCompileTime;
  constexpr int NU = std::decay_t<decltype(L.B)>::ColsAtCompileTime;
  // What a frame measures: one number in the plane (c_y), s_c ∈ R² in three dimensions. A frame's
  // rows of the state have that many entries each.
  constexpr int NC = std::decay_t<decltype(L.C_c)>::RowsAtCompileTime;
  using FrameRows = Eigen::Matrix<double, NC, Eigen::Dynamic, Eigen::RowMajor>;
  const long nc = static_cast<long>(L.C_c.rows());
  Monodromy out;
  out.period = sampling_period(s);
  const std::uint64_t Nt = out.period.ticks, Nf = out.period.frames;
  const double rate = s.camera.rate, latency = s.camera.latency, tol = kScheduleTolerance;
  const auto tick_time = [&](std::uint64_t k) { return static_cast<double>(k) / s.control_rate; };
  const auto capture_time = [&](long j) { return static_cast<double>(j) / rate; };
  const long nx = static_cast<long>(L.A.rows());

  // Force sensor: filter gain α and delay L_f ticks; the filtered readings kept across ticks.
  const auto Lf = static_cast<long>(std::llround(s.force_sensor.latency * s.control_rate));
  const double alpha = s.force_sensor.cutoff > 0 ? -std::expm1(-2.0 * std::numbers::pi * s.force_sensor.cutoff / s.control_rate) : 1.0;
  const long nf = std::max(Lf, alpha < 1.0 ? 1L : 0L);

  // The estimated loop's observer at its steady-state gain for frames every 1 / rate, on the y
  // axis (p, ṗ and, for ca, p̈): frame j's posterior x̂_j = A_o x̂_{j−1} + K δp_wo,j, formed at
  // capture (the update at arrival depends on frames alone), and used at tick k with frame j in
  // use as Φ(t_k − t_j) x̂_j.
  const auto* ob = L.observer ? &*L.observer : nullptr;
  const long no = ob ? (ob->parameters.model == MotionModel::ca ? 3 : 2) : 0;
  std::optional<TargetObserver> filter;
  RowMatrix A_o, K_o;
  if (ob) {
    filter.emplace(ob->parameters, *ob->parameters.measurement_noise);
    const SteadyStateObserver ss = steady_state_observer(*filter, 1.0 / rate);
    A_o = ss.posterior_map.topLeftCorner(no, no);
    K_o = ss.gain.head(no);
  }

  // The state at the start of the period: δx, the frames [j0, −1] still to be used, the readings
  // y_{−nf} … y_{−1}, and with the observer the posteriors of frames [min(j0, −1), −1] (those
  // still to be used and the last one captured, which frame 0's update starts from).
  const long j0 = frame_in_use(0.0, rate, latency);
  const long m = std::max(0L, -j0);
  const long first_frame = std::min(j0, 0L);
  const long first_posterior = std::min(j0, -1L);
  const long mo = ob ? -first_posterior : 0;
  const long n = nx + nc * m + 2 * nf + no * mo;
  const long posterior_column = nx + nc * m + 2 * nf;

  RowMatrix X = RowMatrix::Zero(nx, n);
  X.leftCols(nx).setIdentity();
  std::vector<FrameRows> frames(static_cast<std::size_t>(Nf + static_cast<std::uint64_t>(-first_frame)),
                                 FrameRows::Zero(nc, n));
  for (long j = first_frame; j < 0; ++j) {
    for (long r = 0; r < nc; ++r) frames[static_cast<std::size_t>(j - first_frame)](r, nx + nc * (j - first_frame) + r) = 1.0;
  }
  std::vector<RowMatrix> y(static_cast<std::size_t>(nf) + Nt, RowMatrix::Zero(2, n));
  for (long k = -nf; k < 0; ++k) {
    RowMatrix& r = y[static_cast<std::size_t>(k + nf)];
    r(0, nx + nc * m + 2 * (k + nf)) = 1.0;
    r(1, nx + nc * m + 2 * (k + nf) + 1) = 1.0;
  }

  std::vector<RowMatrix> posteriors;
  if (ob) {
    posteriors.assign(static_cast<std::size_t>(static_cast<long>(Nf) + mo), RowMatrix::Zero(no, n));
    for (long j = first_posterior; j < 0; ++j) {
      posteriors[static_cast<std::size_t>(j - first_posterior)].middleCols(posterior_column + no * (j - first_posterior), no).setIdentity();
    }
  }
  const auto posterior = [&](long j) -> RowMatrix& { return posteriors[static_cast<std::size_t>(j - first_posterior)]; };

  StepCache<NX, NU> steps(L.A, L.B);
  long next_frame = 0;  // the next frame of this period to capture
  const auto capture = [&](long j) {
    frames[static_cast<std::size_t>(j - first_frame)] = L.C_c * X;
    if (ob) posterior(j) = A_o * posterior(j - 1) + K_o * (ob->C_m * X);
  };
  RowMatrix T(L.B.cols(), n), F(2, n);
  for (std::uint64_t k = 0; k < Nt; ++k) {
    const double tk = tick_time(k);
    // Captures due at the tick (t_j <= t_k + tolerance), then the tick.
    while (next_frame < static_cast<long>(Nf) && capture_time(next_frame) <= tk + tol) capture(next_frame++);
    const auto ki = static_cast<long>(k);
    const RowMatrix mk = L.C_F * X;
    if (nf > 0) {
      RowMatrix& yk = y[static_cast<std::size_t>(ki + nf)];
      yk = alpha < 1.0 ? RowMatrix((1.0 - alpha) * y[static_cast<std::size_t>(ki + nf - 1)] + alpha * mk) : mk;
      F = y[static_cast<std::size_t>(ki - Lf + nf)];
    } else {
      F = mk;
    }
    const long j = frame_in_use(tk, rate, latency);
    T = L.G_x * X + L.G_F * F + L.G_c * frames[static_cast<std::size_t>(j - first_frame)];
    if (ob) {
      const RowMatrix estimate = filter->transition(tk - capture_time(j)).topLeftCorner(no, no) * posterior(j);
      T += ob->G_p * estimate.row(0) + ob->G_v * estimate.row(1);
    }
    // To the next tick, stopping at the captures between.
    const double t_next = tick_time(k + 1);
    double t = tk;
    while (next_frame < static_cast<long>(Nf) && capture_time(next_frame) < t_next - tol) {
      const double tj = capture_time(next_frame);
      const Step<NX, NU>& st = steps.at(tj - t);
      X = st.Ad * X + st.Bd * T;
      capture(next_frame++);
      t = tj;
    }
    const Step<NX, NU>& st = steps.at(t_next - t);
    X = st.Ad * X + st.Bd * T;
  }

  // The same quantities one period later: δx, frames [j0 + Nf, Nf − 1], y_{Nt−nf} … y_{Nt−1}.
  Eigen::MatrixXd Phi(n, n);
  Phi.topRows(nx) = X;
  for (long i = 0; i < m; ++i) {
    Phi.middleRows(nx + nc * i, nc) = frames[static_cast<std::size_t>(j0 + static_cast<long>(Nf) + i - first_frame)];
  }
  for (long i = 0; i < nf; ++i) Phi.middleRows(nx + nc * m + 2 * i, 2) = y[static_cast<std::size_t>(static_cast<long>(Nt) - nf + i + nf)];
  for (long i = 0; i < mo; ++i) Phi.middleRows(posterior_column + no * i, no) = posterior(first_posterior + static_cast<long>(Nf) + i);
  out.Phi = Phi;
  return out;
}

/// ρ and the decay rate from the eigenvalues, sorted by decreasing modulus.
inline void set_spectrum(Monodromy& m, std::vector<std::complex<double>> eigenvalues) {
  m.eigenvalues = std::move(eigenvalues);
  m.rho = m.eigenvalues.empty() ? 0.0 : std::abs(m.eigenvalues.front());
  m.decay_rate = -std::log(m.rho) / m.period.period;
}

/// An orthonormal basis of the complement of span V (N × d, d >= 1 orthonormal columns).
inline Eigen::MatrixXd complement(const Eigen::MatrixXd& V) {
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(V);
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(V.rows(), V.rows());
  return Q.rightCols(V.rows() - V.cols());
}

/// The self-motion's basis `self_motion` (n × d, in δq) in a state (δq, δq̇, …) of `size` entries.
inline Eigen::MatrixXd self_motion_columns(const Eigen::MatrixXd& self_motion, Eigen::Index size) {
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(size, self_motion.cols());
  V.topRows(self_motion.rows()) = self_motion;
  return V;
}

/// Φ of a linearisation at an equilibrium whose x_star.self_motion spans the equilibria's manifold
/// (a chain's, the three-dimensional loop's): its eigenvalues, ρ and decay rate on the quotient by it.
template <class Lin>
Monodromy monodromy_on_quotient(const Lin& L, const SensingOptions& s) {
  Monodromy out = monodromy_of(L, s);
  const Eigen::Index d = L.x_star.self_motion.cols();
  if (d == 0) {
    set_spectrum(out, by_modulus(out.Phi));
    return out;
  }
  const Eigen::MatrixXd V = self_motion_columns(L.x_star.self_motion, out.Phi.rows());
  out.self_motion = static_cast<int>(d);
  out.self_motion_residual = (out.Phi * V - V).cwiseAbs().maxCoeff();
  // Φ V = V: in the basis [V W], W the complement, Φ is block triangular, and its other eigenvalues
  // are those of Wᵀ Φ W.
  const Eigen::MatrixXd W = complement(V);
  set_spectrum(out, by_modulus(W.transpose() * out.Phi * W));
  return out;
}

/// Eigenvalues of a continuous loop's Jacobian in (q, q̇) at the state x0 (its first 2n entries; the
/// rest are integrals), by central differences of loop.rhs, on the quotient by `self_motion` (n × d),
/// by decreasing real part.
template <class Loop, class State>
std::vector<std::complex<double>> continuous_eigenvalues_of(const Loop& loop, const State& x0,
                                                            const Eigen::MatrixXd& self_motion) {
  const int nx = 2 * loop.dof();
  auto w = loop.make_workspace();
  Eigen::MatrixXd J(nx, nx);
  State dp(x0.size()), dm(x0.size());
  for (int i = 0; i < nx; ++i) {
    State xp = x0, xm = x0;
    const double h = kDefaultStep * std::max(1.0, std::abs(x0[static_cast<std::size_t>(i)]));
    xp[static_cast<std::size_t>(i)] += h;
    xm[static_cast<std::size_t>(i)] -= h;
    loop.rhs(xp, dp, 0.0, w);
    loop.rhs(xm, dm, 0.0, w);
    for (int r = 0; r < nx; ++r) J(r, i) = (dp[static_cast<std::size_t>(r)] - dm[static_cast<std::size_t>(r)]) / (2 * h);
  }
  // J V = 0 on the self-motion: the other eigenvalues are those of Wᵀ J W.
  Eigen::MatrixXd reduced = J;
  if (self_motion.cols() > 0) {
    const Eigen::MatrixXd W = complement(self_motion_columns(self_motion, nx));
    reduced = W.transpose() * J * W;
  }
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(reduced, false);
  std::vector<std::complex<double>> out(solver.eigenvalues().begin(), solver.eigenvalues().end());
  std::sort(out.begin(), out.end(), [](auto a, auto b) { return a.real() > b.real() || (a.real() == b.real() && a.imag() > b.imag()); });
  return out;
}

}  // namespace visforce::analysis_detail
