/**
 * \file pose_filter.h
 * \brief The prior's state: position, velocity and the map's offset from the GNSS
 *        frame, with their covariance (a linear Kalman filter, equations F1-F5).
 */
#pragma once

#include <Eigen/Core>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief Noise of the motion model and of the map, and the initial uncertainty. */
struct PoseFilterNoise
{
  /// m/s^2, 1-sigma per axis: the acceleration a constant-velocity prediction misses
  /// (white, eq. F2).
  double accel_sigma = 2.0;
  /// m/s, 1-sigma per axis of the velocity before any measurement.
  double initial_velocity_sigma = 5.0;
  /// m per sqrt(m) of travel: the random walk of the map's offset from the GNSS
  /// frame (the drift of the registrations; eq. F2). <= 0: the map has no offset
  /// state (prior mode: no registrations, the position is the fixes').
  double map_drift_sigma = 0.05;
  /// m/s^2: the largest acceleration the platform can do. A second covariance,
  /// P_bound, takes the filter's steps with it instead of accel_sigma (when
  /// accel_sigma is learnt below it, AccelNoiseEstimator): registrationGateInnovation()
  /// judges a registration against it. <= accel_sigma: P_bound = P.
  double accel_sigma_bound = 0.0;
};

/** \brief A measured position with its covariance, and how it fits the prediction.
 */
struct Innovation
{
  Eigen::Vector3d nu = Eigen::Vector3d::Zero(); ///< measured - predicted (m)
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();  ///< its covariance H P H^T + R
  /// nu^T S^-1 nu; +inf when S is not positive-definite.
  double mahalanobis_squared = 0.0;
};

/** \brief Kalman filter on x = [p, v, b] (9 states, map frame).
 *
 * p is the scan origin, v its velocity, b the offset of the GNSS frame from the map
 * frame: a fix of the antenna reads p + b + R l (eq. F3), a registration reads p
 * (eq. F4), so the fixes pin p + b and the registrations pin p. b is what the
 * registrations drift from the fixes; it walks with the distance travelled.
 *
 * (F1) predict: p += v dt; v, b unchanged.
 * (F2) Q: white acceleration a (sigma_a): [dt^4/4, dt^3/2; dt^3/2, dt^2] sigma_a^2 on
 *      (p, v) per axis; b: sigma_d^2 |v| dt per axis.
 * (F3) GNSS: z = p + b + R l, covariance the fix's.
 * (F4) registration: z = p, covariance the registration's.
 * (F5) update: K = P H^T S^-1, x += K nu, P = (I - K H) P (I - K H)^T + K R K^T.
 *
 * The attitude is not a state: it comes from the IMU or the registration (Prior). */
class PoseFilter
{
public:
  using Vector9d = Eigen::Matrix<double, 9, 1>;
  using Matrix9d = Eigen::Matrix<double, 9, 9>;

  explicit PoseFilter(const PoseFilterNoise& noise = PoseFilterNoise());

  /** \brief Starts at p; v = 0 (initial_velocity_sigma), b = 0. With the offset state
   * the map frame is attached to this first pose: p is exact and the first fix's
   * covariance P_first is b's (where the map lies in the GNSS frame); without it
   * P_first is p's. */
  void initialise(const Eigen::Vector3d& p, const Eigen::Matrix3d& P_first);
  bool
  initialised() const
  {
    return initialised_;
  }

  /** \brief F1, F2 over dt seconds (dt <= 0: nothing). The velocity is first turned
   * by R_turn, the attitude change over dt (a ground platform's velocity follows its
   * heading: constant velocity in the body frame, F1'). A map whose heading is known
   * to `heading_sigma` (rad) from the GNSS frame's moves b by up to heading_sigma
   * times the travel, coherently: b's covariance also gains (heading_sigma |travel|)^2
   * (F2'). */
  void predict(double dt,
               const Eigen::Matrix3d& R_turn = Eigen::Matrix3d::Identity(),
               double heading_sigma = 0.0);

  /** \brief F3: how a fix of the antenna at `antenna` (map frame) with covariance R
   * fits, the lever arm `lever_map` = R_map_scan l. */
  Innovation gnssInnovation(const Eigen::Vector3d& antenna,
                            const Eigen::Matrix3d& R,
                            const Eigen::Vector3d& lever_map) const;
  /** \brief F4: how a registered scan origin with covariance R fits. */
  Innovation registrationInnovation(const Eigen::Vector3d& p,
                                    const Eigen::Matrix3d& R) const;
  /** \brief F4 with P_bound: how it fits a prediction as wide as the platform's
   * largest acceleration (accel_sigma_bound) allows. */
  Innovation registrationGateInnovation(const Eigen::Vector3d& p,
                                        const Eigen::Matrix3d& R) const;

  /** \brief F5 with F3; false (nothing changed) when S is not positive-definite. */
  bool updateGnss(const Eigen::Vector3d& antenna,
                  const Eigen::Matrix3d& R,
                  const Eigen::Vector3d& lever_map);
  /** \brief F5 with F4; false (nothing changed) when S is not positive-definite. */
  bool updateRegistration(const Eigen::Vector3d& p, const Eigen::Matrix3d& R);

  /** \brief A jump the evidence showed to be real (MahalanobisGate): the measured
   * quantity's block (b with registrations, else p) gains nu nu^T, so that the next
   * update follows the measurement. */
  void acceptJump(const Eigen::Vector3d& nu);

  /** \brief The map frame moved by delta in the GNSS frame: b -= delta. */
  void shiftMapFrame(const Eigen::Vector3d& delta);

  /** \brief The acceleration noise of the next predictions (F2; m/s^2). */
  void
  setAccelSigma(double sigma)
  {
    noise_.accel_sigma = sigma;
  }
  double
  accelSigma() const
  {
    return noise_.accel_sigma;
  }

  /** \brief The velocity is unknown again (after a jump of the pose). */
  void forgetVelocity();
  /** \brief False until a position measurement at a later time than the first pose
   * (or than forgetVelocity()) has measured the velocity; a prediction alone does not.
   */
  bool
  velocityKnown() const
  {
    return velocity_measured_;
  }

  Eigen::Vector3d
  position() const
  {
    return x_.segment<3>(0);
  }
  Eigen::Vector3d
  velocity() const
  {
    return x_.segment<3>(3);
  }
  Eigen::Vector3d
  mapOffset() const
  {
    return x_.segment<3>(6);
  }
  const Matrix9d&
  covariance() const
  {
    return P_;
  }
  Eigen::Matrix3d
  positionCovariance() const
  {
    return P_.block<3, 3>(0, 0);
  }
  /** \brief Sets the position (e.g. to a registered pose whose update was skipped).
   */
  void setPosition(const Eigen::Vector3d& p);

private:
  Innovation innovation(const Eigen::Matrix<double, 3, 9>& H,
                        const Eigen::Vector3d& z,
                        const Eigen::Matrix3d& R,
                        const Matrix9d& P) const;
  bool update(const Eigen::Matrix<double, 3, 9>& H,
              const Eigen::Vector3d& z,
              const Eigen::Matrix3d& R);

  PoseFilterNoise noise_;
  bool has_offset_state_;
  bool initialised_ = false;
  bool predicted_since_start_ = false; ///< a predict() with dt > 0 since the start
  bool velocity_measured_ = false;     ///< see velocityKnown()
  Vector9d x_ = Vector9d::Zero();
  Matrix9d P_ = Matrix9d::Zero();
  Matrix9d P_bound_ = Matrix9d::Zero(); ///< P with accel_sigma_bound (see there)
};

} // namespace mapper
} // namespace pcl_penalty_icp
