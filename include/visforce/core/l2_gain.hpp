#pragma once
// The smallest γ of a dissipation inequality V̇ ≤ −xᵀAx + xᵀBw − ½‖z‖² … in the form of Theorem 2:
// P(γ) = A − (1/(2γ²)) B Bᵀ ⪰ 0 for every γ ≥ γ_min = √(λ_max(BBᵀ, A) / 2), when A ≻ 0. Shared by the
// planar chain's certificate and the three-dimensional loop's.
#include <optional>

#include <Eigen/Core>

namespace visforce {

/// γ_min for A = Q − ½ εᵀε (symmetric) and B; nullopt when A is not positive definite.
std::optional<double> smallest_l2_gain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

/// The smallest eigenvalue of a symmetric matrix.
double smallest_eigenvalue(const Eigen::MatrixXd& P);

}  // namespace visforce
