// The mapper checks that need the paper's scale. On `mini` (test_mapper.cpp, a
// 480 m loop) the drifts they look for are too small to call: the baseline's ATE is
// 1.5x the penalty's and penalty-gnss's pitch error 0.42 deg RMS.
// - skidoo (2 km, clear GNSS, one scan in 5): the baseline does not close the loop;
//   its gap and ATE are several times the penalty's. Clear GNSS, so the penalty's
//   error is the method's, not the receiver's.
// - lake (0.8 km, one scan in 10): the attitude penalty removes the pitch drift that a
//   single GNSS penalty point leaves.
#include "mapper_test_runs.h"

#include <gtest/gtest.h>

#include <memory>

namespace mp = pcl_penalty_icp::mapper;

namespace {

struct Skidoo
{
  static constexpr const char* preset = "skidoo";
  static constexpr int every_n = 5;
  static std::vector<mp::MapperMode>
  modes()
  {
    return {mp::MapperMode::Baseline, mp::MapperMode::Penalty};
  }
};
using SkidooMapping = ppi_test::PresetFixture<Skidoo>;

// The penalty closes the loop and the baseline does not: its gap and its absolute
// trajectory error are several times larger. Several = 3x. On lake the gap holds
// (bench_paper: 4.10 vs 0.015 m) but not the ATE (3.71 vs 2.26 m): there the penalty's
// error is held by the dense trail's Single fixes (sigma 1-3 m).
TEST_F(SkidooMapping, BaselineDoesNotCloseTheLoop)
{
  const auto& gt = runs_->dataset->groundTruth();
  const auto& pen = runs_->trajectory(mp::MapperMode::Penalty);
  const auto& base = runs_->trajectory(mp::MapperMode::Baseline);
  const double gap_pen = ppi_test::loopGap(pen, gt);
  const double gap_base = ppi_test::loopGap(base, gt);
  const double ate_pen = ppi_test::ateRms(pen, gt);
  const double ate_base = ppi_test::ateRms(base, gt);
  std::cout << "loop gap (m): baseline " << gap_base << " penalty " << gap_pen
            << "; ATE (m): baseline " << ate_base << " penalty " << ate_pen << "\n";
  EXPECT_GE(gap_base, 3.0 * gap_pen);
  EXPECT_GE(ate_base, 3.0 * ate_pen);
  // The baseline's drift left ICP's reach: the loop stays open.
  EXPECT_GE(gap_base, mp::MapperConfig().icp.max_correspondence_distance);
  EXPECT_EQ(runs_->runs.at(mp::MapperMode::Penalty).fallbacks, 0u);
}

struct Lake
{
  static constexpr const char* preset = "lake";
  static constexpr int every_n = 10;
  static std::vector<mp::MapperMode>
  modes()
  {
    return {mp::MapperMode::PenaltyGnss, mp::MapperMode::Penalty};
  }
};
class LakeMapping : public ppi_test::PresetFixture<Lake>
{
protected:
  static double
  pitchRms(mp::MapperMode mode, std::size_t first, std::size_t last)
  {
    return ppi_test::pitchRms(
        runs_->trajectory(mode), runs_->dataset->groundTruth(), first, last);
  }
};

// penalty-gnss shows the pitch drift that the attitude penalty removes. The paper saw
// it on an open straight; in the simulation ICP holds the pitch on lake's 160 m open
// straight (both ~0.1 deg, printed below), and the drift shows where GNSS is poor: on
// the dense trail one GNSS point lets the pitch wander by 1-2 deg while the attitude
// penalty holds it. Checked over the whole run.
TEST_F(LakeMapping, AttitudePenaltyRemovesThePitchDrift)
{
  const std::size_t n = runs_->dataset->size();
  const double pg = pitchRms(mp::MapperMode::PenaltyGnss, 0, n - 1);
  const double p = pitchRms(mp::MapperMode::Penalty, 0, n - 1);
  const auto& s = runs_->dataset->sensor();
  const auto first = std::stoul(s.at("open_straight_first_scan"));
  const auto last = std::stoul(s.at("open_straight_last_scan"));
  std::cout << "pitch error RMS (deg), whole run: penalty-gnss " << pg * 180 / M_PI
            << " penalty " << p * 180 / M_PI << "; open straight: penalty-gnss "
            << pitchRms(mp::MapperMode::PenaltyGnss, first, last) * 180 / M_PI
            << " penalty "
            << pitchRms(mp::MapperMode::Penalty, first, last) * 180 / M_PI << "\n";
  // There is a drift to remove: twice the IMU's pitch noise, the most the attitude
  // penalty can hold pitch to (penalty-gnss drifted 1.10 deg when this test was
  // written, 0.48 since back faces are not matched).
  const double imu_sigma = std::stod(s.at("imu_roll_pitch_sigma_deg")) * M_PI / 180;
  EXPECT_GE(pg, 2.0 * imu_sigma);
  EXPECT_LE(p, 0.5 * pg);
}

} // namespace
