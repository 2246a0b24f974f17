#include <pcl_penalty_icp/io/enu.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace pcl_penalty_icp::io;

TEST(Enu, OriginAtFirstFix)
{
  EnuConverter enu;
  EXPECT_FALSE(enu.hasOrigin());
  EXPECT_THROW(enu.origin(), std::logic_error);
  const Eigen::Vector3d o(49.015003823272, 8.4342971002335, 116.43032836914);
  EXPECT_TRUE(enu.toEnu(o).isZero(1e-9));
  ASSERT_TRUE(enu.hasOrigin());
  EXPECT_TRUE(enu.origin().isApprox(o, 1e-14));
  // 0.001 deg of latitude is ~111.2 m north at 49 deg.
  const Eigen::Vector3d north = enu.toEnu(o + Eigen::Vector3d(0.001, 0, 0));
  EXPECT_NEAR(north.x(), 0.0, 1e-6);
  EXPECT_NEAR(north.y(), 111.2, 0.2);
  EXPECT_NEAR(north.z(), 0.0, 1e-2); // the tangent plane drops below the ellipsoid
  // 0.001 deg of longitude is ~73.1 m east at 49 deg.
  const Eigen::Vector3d east = enu.toEnu(o + Eigen::Vector3d(0, 0.001, 2.0));
  EXPECT_NEAR(east.x(), 73.1, 0.2);
  EXPECT_NEAR(east.z(), 2.0, 1e-2);
  // Reverse is the inverse.
  const Eigen::Vector3d back = enu.toGeodetic(east);
  EXPECT_NEAR(back.x(), o.x(), 1e-11);
  EXPECT_NEAR(back.y(), o.y() + 0.001, 1e-11);
  EXPECT_NEAR(back.z(), o.z() + 2.0, 1e-6);
}

TEST(Enu, GivenOriginAndCopies)
{
  EnuConverter enu(Eigen::Vector3d(46.78, -71.27, 80.0));
  EnuConverter copy = enu;
  const Eigen::Vector3d p(46.781, -71.269, 85.0);
  EXPECT_TRUE(copy.toEnu(p).isApprox(enu.toEnu(p), 1e-12));
  EXPECT_TRUE(copy.origin().isApprox(Eigen::Vector3d(46.78, -71.27, 80.0)));
}

TEST(Enu, CovarianceIsRotatedIntoTheMapFrame)
{
  EnuConverter enu(Eigen::Vector3d(45.0, 10.0, 0.0));
  Eigen::Matrix3d cov = Eigen::Vector3d(4.0, 0.01, 9.0).asDiagonal(); // long east axis
  // At the origin nothing changes.
  GnssFix at_origin
      = enu.toFix(1.0, Eigen::Vector3d(45.0, 10.0, 0.0), cov, GnssStatus::Single);
  EXPECT_TRUE(at_origin.covariance.isApprox(cov, 1e-12));
  ASSERT_TRUE(at_origin.lat_lon_alt);

  // One degree of longitude east the meridians converge: the local frame there is
  // turned counter-clockwise about up by ~dlon*sin(lat).
  const Eigen::Vector3d far(45.0, 11.0, 0.0);
  const Eigen::Matrix3d R = enu.rotationToMap(far);
  EXPECT_TRUE((R.transpose() * R).isIdentity(1e-12));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  const Eigen::Vector3d local_east_in_map = R * Eigen::Vector3d::UnitX();
  const double turn = std::atan2(local_east_in_map.y(), local_east_in_map.x());
  EXPECT_NEAR(turn, std::sin(M_PI / 4) * M_PI / 180.0, 2e-4);
  const GnssFix f = enu.toFix(2.0, far, cov, GnssStatus::Fixed);
  EXPECT_TRUE(f.covariance.isApprox(R * cov * R.transpose(), 1e-12));
  EXPECT_GT(std::abs(f.covariance(0, 1)),
            1e-3); // the ellipse is no longer axis aligned
  EXPECT_NEAR(f.covariance.trace(), cov.trace(), 1e-9);
  EXPECT_EQ(f.status, GnssStatus::Fixed);
}

TEST(Enu, RejectsInvalidGeodetic)
{
  EnuConverter enu;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Eigen::Vector3d& bad : {Eigen::Vector3d(90.5, 0, 0),
                                     Eigen::Vector3d(-91, 0, 0),
                                     Eigen::Vector3d(0, 180.1, 0),
                                     Eigen::Vector3d(0, -181, 0),
                                     Eigen::Vector3d(nan, 0, 0),
                                     Eigen::Vector3d(0, 0, nan)}) {
    EXPECT_THROW(enu.toEnu(bad), std::runtime_error) << bad.transpose();
    EXPECT_FALSE(enu.hasOrigin());
  }
  try {
    checkGeodetic(Eigen::Vector3d(95, 0, 0));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("latitude 95 deg is outside [-90, 90]"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(checkGeodetic(Eigen::Vector3d(-90, 180, -50)));
}

TEST(GnssStatusMapping, NavSat)
{
  const Eigen::Matrix3d cm = Eigen::Vector3d(1e-4, 1e-4, 4e-4).asDiagonal();
  const Eigen::Matrix3d dm = Eigen::Vector3d(0.09, 0.09, 0.36).asDiagonal();
  EXPECT_EQ(gnssStatusFromNavSat(kNavSatNoFix, cm, true), GnssStatus::NoFix);
  EXPECT_EQ(gnssStatusFromNavSat(kNavSatFix, cm, true), GnssStatus::Single);
  EXPECT_EQ(gnssStatusFromNavSat(kNavSatSbasFix, cm, true), GnssStatus::Single);
  EXPECT_EQ(gnssStatusFromNavSat(kNavSatGbasFix, cm, true), GnssStatus::Fixed);
  EXPECT_EQ(gnssStatusFromNavSat(kNavSatGbasFix, dm, true), GnssStatus::Float);
  EXPECT_EQ(gnssStatusFromNavSat(kNavSatGbasFix, dm, false), GnssStatus::Fixed);
  EXPECT_EQ(gnssStatusFromNavSat(-5, cm, true), GnssStatus::NoFix);
  for (GnssStatus s : {GnssStatus::NoFix, GnssStatus::Single, GnssStatus::Fixed})
    EXPECT_EQ(gnssStatusFromNavSat(navSatStatusFromGnssStatus(s), cm, true), s);
}

TEST(GnssStatusMapping, OxtsPosMode)
{
  EXPECT_EQ(gnssStatusFromOxtsPosMode(0), GnssStatus::NoFix);
  EXPECT_EQ(gnssStatusFromOxtsPosMode(1), GnssStatus::NoFix);
  EXPECT_EQ(gnssStatusFromOxtsPosMode(3), GnssStatus::Single);
  EXPECT_EQ(gnssStatusFromOxtsPosMode(4), GnssStatus::Single);
  EXPECT_EQ(gnssStatusFromOxtsPosMode(5), GnssStatus::Float);
  EXPECT_EQ(gnssStatusFromOxtsPosMode(6), GnssStatus::Fixed);
  EXPECT_EQ(gnssStatusFromOxtsPosMode(16), GnssStatus::Fixed);
  EXPECT_EQ(gnssStatusFromOxtsPosMode(7), GnssStatus::Single);
}
