#pragma once
// Central finite differences shared by the derivative tests.
//
// Step size. A central difference (f(x+h) - f(x-h)) / 2h has a truncation error h² |f'''| / 6
// and a rounding error of about eps |f| / h (eps = 2.2e-16). With h = 1e-6 the truncation part is
// ~1e-13 |f'''| and the rounding part ~2e-10 |f|, so a derivative comes out to ~1e-9 relative to
// the function's own scale: tolerances of 1e-7..1e-8 (times that scale) leave a wide margin.
//
// Nested differences (a derivative of a derivative that is itself a finite difference) divide
// the inner rounding error by h once more: the error is ~eps |f| / h² + h² |f''''|, smallest near
// h = eps^(1/4) ~ 1e-4, where it is ~1e-8 |f|. Use kNestedStep for both levels. When the outer
// function varies fast (large |f'''|, e.g. along a trajectory with large accelerations), the
// outer h² truncation term dominates; derivative_fourth_order cuts it to h⁴ |f⁽⁵⁾| / 30.
//
// The helpers divide by the step actually taken ((x+h) - (x-h) as rounded), not by 2h.
#include <type_traits>
#include <utility>

#include "visforce/core/types.hpp"

namespace visforce::fd {

inline constexpr double kStep = 1e-6;
inline constexpr double kNestedStep = 1e-4;

namespace detail {
// The value type of a callable's result: double stays double; an Eigen expression or matrix
// becomes its plain (evaluated, fixed-size) matrix type.
template <class T>
struct plain {
  using type = T;
};
template <class T>
  requires requires { typename T::PlainObject; }
struct plain<T> {
  using type = typename T::PlainObject;
};
template <class F, class Arg>
using result_t = typename plain<std::decay_t<std::invoke_result_t<F&, Arg>>>::type;
}  // namespace detail

/// d/dt f(t): f maps double to double or to any fixed-size Eigen type (Vec2, Mat2, ...).
template <class F>
detail::result_t<F, double> derivative(F&& f, double t, double h = kStep) {
  using R = detail::result_t<F, double>;
  const double tp = t + h, tm = t - h;
  const R fp = f(tp), fm = f(tm);
  const R d = (fp - fm) / (tp - tm);
  return d;
}

/// d/dt f(t) by the five-point stencil (f(t-2h) - 8 f(t-h) + 8 f(t+h) - f(t+2h)) / 12h:
/// truncation h⁴ |f⁽⁵⁾| / 30, rounding ~1.5 eps |f| / h.
template <class F>
detail::result_t<F, double> derivative_fourth_order(F&& f, double t, double h = kNestedStep) {
  using R = detail::result_t<F, double>;
  const R f_m2 = f(t - 2.0 * h), f_m1 = f(t - h), f_p1 = f(t + h), f_p2 = f(t + 2.0 * h);
  const R d = (f_m2 - 8.0 * f_m1 + 8.0 * f_p1 - f_p2) / (12.0 * h);
  return d;
}

/// Directional derivative d/dt f(x + t dx) at t = 0, for f of a Vec2.
template <class F>
detail::result_t<F, const Vec2&> derivative_along(F&& f, const Vec2& x, const Vec2& dx, double h = kStep) {
  return derivative([&](double t) { return f(Vec2(x + t * dx)); }, 0.0, h);
}

/// Jacobian ∂f/∂x (2x2) of f: Vec2 -> Vec2; column j is the difference along e_j.
template <class F>
Mat2 jacobian(F&& f, const Vec2& x, double h = kStep) {
  Mat2 J;
  for (int j = 0; j < 2; ++j) {
    Vec2 xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    J.col(j) = (Vec2(f(xp)) - Vec2(f(xm))) / (xp[j] - xm[j]);
  }
  return J;
}

/// Gradient ∂f/∂x of f: Vec2 -> double.
template <class F>
Vec2 gradient(F&& f, const Vec2& x, double h = kStep) {
  Vec2 g;
  for (int j = 0; j < 2; ++j) {
    Vec2 xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    g[j] = (f(xp) - f(xm)) / (xp[j] - xm[j]);
  }
  return g;
}

}  // namespace visforce::fd
