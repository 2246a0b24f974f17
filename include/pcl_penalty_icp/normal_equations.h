/**
 * \file normal_equations.h
 * \brief The one double-precision accumulator of the 6x6 linearised least squares that
 *        every estimator overload and every penalty routes into.
 *
 * Each term is a weighted projected residual r = n^T e, e = q - p, with p the current
 * (transformed) source point. The increment x = [omega; t] moves p to
 * c + R(omega) (p - c) + t, i.e. it rotates about a local centre c (the scan
 * centroid, not the map origin: far from the origin, rotation and translation would be
 * nearly collinear and the system badly conditioned). To first order r(x) = r - J
 * x with J = [((p - c) x n)^T, n^T], so the Gauss-Newton step solves (sum w J^T J) x =
 * sum w J^T r.
 */
#pragma once

#include <Eigen/Core>

namespace pcl_penalty_icp {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

/** \brief The scaling S = diag(1/L, 1/L, 1/L, 1, 1, 1) that puts the rotation of a
 * 6x6 information matrix H (NormalEquations' parametrisation) in metres: L^2 =
 * tr(H_rot) / tr(H_trans) (1 when either trace is not positive). S H S is what
 * NormalEquations::solve and poseCovariance() threshold. */
Vector6d rotationInMetresScaling(const Matrix6d& H);

class NormalEquations
{
public:
  explicit NormalEquations(const Eigen::Vector3d& centre = Eigen::Vector3d::Zero())
  : centre_(centre)
  {}

  /** \brief Adds w (n^T (q - p))^2. Non-finite input or w <= 0 is skipped (returns
   * false). */
  bool addTerm(const Eigen::Vector3d& p,
               const Eigen::Vector3d& q,
               const Eigen::Vector3d& n,
               double w);

  /** \brief Adds e^T Omega e, e = q - p, for a symmetric positive semi-definite 3x3
   * information Omega: the sum of the terms w_i (n_i^T e)^2 of eq. 3 with
   * Omega = sum_i w_i n_i n_i^T, accumulated at once. With a = p - c and
   * M = [[a]_x; I] (6x3), J_i = M n_i, so H += M Omega M^T, g += M Omega e. Non-finite
   * input or a zero Omega is skipped (returns false). */
  bool addInformationTerm(const Eigen::Vector3d& p,
                          const Eigen::Vector3d& q,
                          const Eigen::Matrix3d& omega);

  /** \brief Adds w (n^T (d_q - d))^2 for a direction d (the current, rotated scan
   * vector) against d_q: J = [(d x n)^T, 0], translation does not enter. Non-finite
   * input or w <= 0 is skipped (returns false). */
  bool addDirectionTerm(const Eigen::Vector3d& d,
                        const Eigen::Vector3d& d_q,
                        const Eigen::Vector3d& n,
                        double w);

  /** \brief Adds another accumulator with the same centre (OpenMP reduction). */
  void merge(const NormalEquations& other);

  /** \brief Multiplies every accumulated term by f (the 1/M and 1/K of eq. 4). */
  void
  scale(double f)
  {
    H_ *= f;
    g_ *= f;
    cost_ *= f;
  }

  /** \brief Row of the Jacobian of r = n^T e with respect to x (for tests). */
  static Vector6d jacobian(const Eigen::Vector3d& p,
                           const Eigen::Vector3d& n,
                           const Eigen::Vector3d& c);

  /** \brief Solves H x = g. Directions the terms do not constrain are left at zero:
   * with rotation expressed in metres (times the terms' characteristic lever arm), H is
   * eigen-decomposed and eigenvalues below `relative_threshold` times the largest are
   * treated as null (pseudo-inverse).
   * \param[out] rank number of constrained directions (optional). */
  Vector6d solve(double relative_threshold = 1e-9, int* rank = nullptr) const;

  /** \brief The 4x4 transform of increment x about centre c: R(omega) exactly
   * (axis-angle), translation c + t - R c. */
  static Eigen::Matrix4d incrementToTransform(const Vector6d& x,
                                              const Eigen::Vector3d& centre);

  /** \brief H = sum w J^T J (full symmetric matrix). */
  Matrix6d
  hessian() const
  {
    return H_.selfadjointView<Eigen::Lower>();
  }
  const Vector6d&
  gradient() const
  {
    return g_;
  }
  /** \brief sum w r^2 at x = 0. */
  double
  cost() const
  {
    return cost_;
  }
  std::size_t
  terms() const
  {
    return terms_;
  }
  const Eigen::Vector3d&
  centre() const
  {
    return centre_;
  }

private:
  /// Adds w r^2 with Jacobian row J (false for non-finite input or w <= 0).
  bool accumulate(const Vector6d& J, double r, double w);

  Eigen::Vector3d centre_;
  Matrix6d H_ = Matrix6d::Zero();
  Vector6d g_ = Vector6d::Zero();
  double cost_ = 0.0;
  std::size_t terms_ = 0;
};

} // namespace pcl_penalty_icp
