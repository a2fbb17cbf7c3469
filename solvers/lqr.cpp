#include "solvers/lqr.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "solvers/message_number.h"

namespace idlearn {
namespace {

constexpr const char* kSolver = "SolveContinuousAlgebraicRiccati: ";
constexpr int kMaxSignIterations = 100;
constexpr int kMaxRefinements = 3;

std::string Shape(const Eigen::MatrixXd& m) { return std::to_string(m.rows()) + "x" + std::to_string(m.cols()); }

std::string ComplexText(std::complex<double> value) {
  std::ostringstream text;
  text.precision(6);
  text << value.real() << (value.imag() < 0.0 ? "-" : "+") << std::abs(value.imag()) << "i";
  return text.str();
}

[[noreturn]] void Reject(const std::string& problem) { throw std::invalid_argument(kSolver + problem); }

void CheckFinite(const Eigen::MatrixXd& m, const char* name) {
  if (!m.allFinite()) Reject(std::string(name) + " has a non-finite entry");
}

/// Throws unless `m` is symmetric and its smallest eigenvalue is >= 0 (`definite`: > 0) up to rounding.
void CheckSymmetricSemidefinite(const Eigen::MatrixXd& m, const char* name, bool definite) {
  const double scale = std::max(1.0, m.cwiseAbs().maxCoeff());
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-10 * scale) Reject(std::string(name) + " must be symmetric");
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(0.5 * (m + m.transpose()), Eigen::EigenvaluesOnly);
  const double smallest = eigen.eigenvalues().minCoeff();
  if (definite && !(smallest > 1e-14 * scale)) {
    Reject(std::string(name) + " must be positive definite (smallest eigenvalue " + MessageNumber(smallest) + ")");
  }
  if (!definite && smallest < -1e-12 * scale) {
    Reject(std::string(name) + " must be positive semidefinite, it is indefinite (smallest eigenvalue " +
           MessageNumber(smallest) + ")");
  }
}

/// Smallest singular value of [A - lambda I, other] (other: n x m, PBH controllability) or of its transpose
/// form [A - lambda I; other] (other: k x n, observability).
double PbhSmallestSingularValue(const Eigen::MatrixXd& a, std::complex<double> lambda, const Eigen::MatrixXd& other,
                                bool columns) {
  const Eigen::Index n = a.rows();
  const Eigen::MatrixXcd shifted = a.cast<std::complex<double>>() - lambda * Eigen::MatrixXcd::Identity(n, n);
  Eigen::MatrixXcd stacked = columns ? Eigen::MatrixXcd(n, n + other.cols()) : Eigen::MatrixXcd(n + other.rows(), n);
  stacked << shifted, other.cast<std::complex<double>>();  // side by side, or one above the other
  const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(stacked);
  return svd.singularValues()(n - 1);
}

/// Throws naming the eigenvalue if an eigenvalue of A with Re >= 0 is not controllable from B, or one on the
/// imaginary axis is not observable from Q.
void CheckStabilizableAndNoUnobservableAxisModes(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                                 const Eigen::MatrixXd& q) {
  const double scale_a = std::max(1.0, a.cwiseAbs().maxCoeff());
  const double axis_tolerance = 1e-9 * scale_a;
  const Eigen::EigenSolver<Eigen::MatrixXd> eigen(a, false);
  const double controllability_tolerance = 1e-10 * std::max(scale_a, b.cwiseAbs().maxCoeff());
  const double observability_tolerance = 1e-10 * std::max(scale_a, q.cwiseAbs().maxCoeff());
  for (Eigen::Index i = 0; i < eigen.eigenvalues().size(); ++i) {
    const std::complex<double> lambda = eigen.eigenvalues()(i);
    if (lambda.real() < -axis_tolerance) continue;
    if (PbhSmallestSingularValue(a, lambda, b, true) <= controllability_tolerance) {
      Reject("(A, B) is not stabilizable: the mode of A at eigenvalue " + ComplexText(lambda) +
             " (real part >= 0) is not controllable from B");
    }
    if (lambda.real() <= axis_tolerance && PbhSmallestSingularValue(a, lambda, q, false) <= observability_tolerance) {
      Reject("no stabilizing solution: the mode of A at eigenvalue " + ComplexText(lambda) +
             " on the imaginary axis is not observable from Q (the Hamiltonian has imaginary eigenvalues)");
    }
  }
}

Eigen::MatrixXd Residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g, const Eigen::MatrixXd& q,
                         const Eigen::MatrixXd& p) {
  return a.transpose() * p + p * a - p * g * p + q;
}

/// Solves Ac^T X + X Ac = -C (C symmetric) through the Kronecker form (n^2 unknowns).
Eigen::MatrixXd SolveLyapunov(const Eigen::MatrixXd& ac, const Eigen::MatrixXd& c) {
  const Eigen::Index n = ac.rows();
  Eigen::MatrixXd kron = Eigen::MatrixXd::Zero(n * n, n * n);
  // vec(Ac^T X) = (I kron Ac^T) vec(X), vec(X Ac) = (Ac^T kron I) vec(X), column-major vec.
  for (Eigen::Index j = 0; j < n; ++j) {
    kron.block(j * n, j * n, n, n) += ac.transpose();
    for (Eigen::Index i = 0; i < n; ++i) kron.block(j * n, i * n, n, n).diagonal().array() += ac(i, j);
  }
  const Eigen::VectorXd rhs = -Eigen::Map<const Eigen::VectorXd>(c.data(), n * n);
  const Eigen::VectorXd x = kron.partialPivLu().solve(rhs);
  const Eigen::MatrixXd solution = Eigen::Map<const Eigen::MatrixXd>(x.data(), n, n);
  return 0.5 * (solution + solution.transpose());
}

double MaxRealPart(const Eigen::MatrixXd& m) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(m, false).eigenvalues().real().maxCoeff();
}

}  // namespace

LqrSolution SolveContinuousAlgebraicRiccati(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                            const Eigen::MatrixXd& q, const Eigen::MatrixXd& r) {
  if (a.rows() < 1 || a.rows() != a.cols()) Reject("A must be square and non-empty, got " + Shape(a));
  const Eigen::Index n = a.rows();
  if (b.rows() != n || b.cols() < 1) {
    Reject("B must have as many rows as A (" + std::to_string(n) + ") and >= 1 column, got " + Shape(b));
  }
  const Eigen::Index m = b.cols();
  if (q.rows() != n || q.cols() != n) Reject("Q must be " + Shape(a) + " like A, got " + Shape(q));
  if (r.rows() != m || r.cols() != m) {
    Reject("R must be " + std::to_string(m) + "x" + std::to_string(m) + " (B has " + std::to_string(m) +
           " columns), got " + Shape(r));
  }
  CheckFinite(a, "A");
  CheckFinite(b, "B");
  CheckFinite(q, "Q");
  CheckFinite(r, "R");
  CheckSymmetricSemidefinite(q, "Q", false);
  CheckSymmetricSemidefinite(r, "R", true);
  const Eigen::MatrixXd q_sym = 0.5 * (q + q.transpose());
  const Eigen::MatrixXd r_sym = 0.5 * (r + r.transpose());
  CheckStabilizableAndNoUnobservableAxisModes(a, b, q_sym);

  const Eigen::LLT<Eigen::MatrixXd> r_factor(r_sym);
  const Eigen::MatrixXd r_inv_bt = r_factor.solve(b.transpose());  // R^-1 B^T (m x n)
  const Eigen::MatrixXd g = b * r_inv_bt;                          // B R^-1 B^T
  Eigen::MatrixXd hamiltonian(2 * n, 2 * n);
  hamiltonian << a, -0.5 * (g + g.transpose()), -q_sym, -a.transpose();

  const double h_scale = std::max(1.0, hamiltonian.cwiseAbs().maxCoeff());
  const Eigen::EigenSolver<Eigen::MatrixXd> h_eigen(hamiltonian, false);
  if (h_eigen.eigenvalues().real().cwiseAbs().minCoeff() <= 1e-9 * h_scale) {
    Reject("no stabilizing solution: the Hamiltonian has eigenvalues on the imaginary axis");
  }

  // Matrix sign function by the scaled Newton iteration.
  Eigen::MatrixXd z = hamiltonian;
  bool converged = false;
  for (int iteration = 0; iteration < kMaxSignIterations && !converged; ++iteration) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(z);
    const double log_abs_det = lu.matrixLU().diagonal().array().abs().log().sum();
    if (!std::isfinite(log_abs_det)) {
      throw std::runtime_error(std::string(kSolver) + "the sign iteration met a singular matrix");
    }
    const double c = std::exp(log_abs_det / static_cast<double>(2 * n));
    const Eigen::MatrixXd next = 0.5 * (z / c + c * lu.inverse());
    const double change = (next - z).lpNorm<1>();
    converged = change <= 1e-12 * next.lpNorm<1>();
    z = next;
  }
  if (!converged) throw std::runtime_error(std::string(kSolver) + "the sign iteration of the Hamiltonian diverged");

  Eigen::MatrixXd lhs(2 * n, n), rhs(2 * n, n);
  lhs << z.topRightCorner(n, n), z.bottomRightCorner(n, n) + Eigen::MatrixXd::Identity(n, n);
  rhs << -(z.topLeftCorner(n, n) + Eigen::MatrixXd::Identity(n, n)), -z.bottomLeftCorner(n, n);
  Eigen::MatrixXd p = lhs.colPivHouseholderQr().solve(rhs);
  p = 0.5 * (p + p.transpose());

  // Newton-Kleinman refinement, kept only while it reduces the residual.
  double residual = Residual(a, g, q_sym, p).norm();
  for (int refinement = 0; refinement < kMaxRefinements && residual > 0.0; ++refinement) {
    const Eigen::MatrixXd k = r_factor.solve(b.transpose() * p);
    const Eigen::MatrixXd closed_loop = a - b * k;
    if (!(MaxRealPart(closed_loop) < 0.0)) break;
    const Eigen::MatrixXd refined = SolveLyapunov(closed_loop, q_sym + k.transpose() * r_sym * k);
    const double refined_residual = Residual(a, g, q_sym, refined).norm();
    if (!(refined_residual < residual)) break;
    p = refined;
    residual = refined_residual;
  }

  LqrSolution solution;
  solution.cost_to_go = p;
  solution.gain = r_factor.solve(b.transpose() * p);
  if (!solution.gain.allFinite() || !(MaxRealPart(a - b * solution.gain) < 0.0)) {
    throw std::runtime_error(std::string(kSolver) +
                             "the solution does not stabilize A - B K (ill-conditioned Hamiltonian)");
  }
  return solution;
}

Eigen::Matrix<double, 1, 2> DoubleIntegratorLqrGain(double position_weight, double velocity_weight,
                                                    double effort_weight) {
  const auto check = [](double value, bool strictly_positive, const char* name) {
    const bool ok = std::isfinite(value) && (strictly_positive ? value > 0.0 : value >= 0.0);
    if (!ok) {
      throw std::invalid_argument(std::string("DoubleIntegratorLqrGain: ") + name + " must be finite and " +
                                  (strictly_positive ? "> 0" : ">= 0") + ", got " + MessageNumber(value));
    }
  };
  check(position_weight, true, "position_weight (qp)");
  check(velocity_weight, false, "velocity_weight (qv)");
  check(effort_weight, true, "effort_weight (r)");
  Eigen::Matrix2d a;
  a << 0.0, 1.0, 0.0, 0.0;
  const Eigen::Vector2d b(0.0, 1.0);
  const Eigen::Matrix2d q = Eigen::Vector2d(position_weight, velocity_weight).asDiagonal();
  const Eigen::Matrix<double, 1, 1> r = Eigen::Matrix<double, 1, 1>::Constant(effort_weight);
  return SolveContinuousAlgebraicRiccati(a, b, q, r).gain;
}

}  // namespace idlearn
