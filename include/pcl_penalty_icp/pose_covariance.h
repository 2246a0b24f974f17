/**
 * \file pose_covariance.h
 * \brief Covariances from the Gauss-Newton information matrix of a registration
 *        (Weighting::Information), in the parametrisation of NormalEquations.
 */
#pragma once

#include <pcl_penalty_icp/normal_equations.h>

namespace pcl_penalty_icp {

/** \brief The variance (m^2) poseCovariance() gives a direction the information does
 * not constrain, and the largest it gives any direction. */
constexpr double kUnconstrainedVariance = 1e6;

/** \brief The covariance of a pose from its information matrix H (6x6, parametrised as
 * [rotation (rad) about a centre c; translation (m)], NormalEquations), by a
 * degeneracy-safe inverse: like NormalEquations::solve, rotation is put in metres
 * (times L = sqrt(tr H_rot / tr H_trans), the terms' lever arm) and H eigen-decomposed;
 * each eigen-direction gets variance 1 / lambda, at most kUnconstrainedVariance, and
 * exactly kUnconstrainedVariance when lambda <= relative_threshold * lambda_max (no
 * information). Those variances are m^2 in the scaled coordinates: a free translation
 * gets 1e6 m^2, a free rotation 1e6 / L^2 rad^2. Never NaN: a zero or non-finite H
 * gives kUnconstrainedVariance * I. */
Matrix6d poseCovariance(const Matrix6d& information, double relative_threshold = 1e-9);

/** \brief The 3x3 covariance of a point `point` (map frame) carried by a pose with
 * covariance `pose_covariance` about `centre`: the increment x = [omega; t] moves it
 * to c + R(omega) (point - c) + t ~= point + omega x (point - c) + t
 * = point - [point - c]_x omega + t, so J = [-[point - c]_x, I] (3x6) and the
 * covariance is J C J^T. */
Eigen::Matrix3d pointCovariance(const Matrix6d& pose_covariance,
                                const Eigen::Vector3d& centre,
                                const Eigen::Vector3d& point);

} // namespace pcl_penalty_icp
