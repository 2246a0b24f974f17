// MapperConfig: mode names, the YAML loader (unknown keys named) and its writer.
#include <pcl_penalty_icp/mapper/mapper.h>
#include <pcl_penalty_icp/mapper/mapper_config.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;
namespace mp = pcl_penalty_icp::mapper;
namespace io = pcl_penalty_icp::io;

namespace {

TEST(MapperConfig, ModesAndYaml)
{
  EXPECT_EQ(mp::parseMapperMode("penalty-gnss"), mp::MapperMode::PenaltyGnss);
  EXPECT_EQ(mp::toString(mp::parseMapperMode("Baseline")), "baseline");
  EXPECT_THROW(mp::parseMapperMode("icp"), std::invalid_argument);
  const auto dir
      = fs::temp_directory_path() / ("ppi_cfg_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    std::ofstream f(dir / "ok.yaml");
    f << "mode: baseline\nmap:\n  epsilon: 0.1\npenalties:\n  attitude:\n"
         "    heading_stddev: 0.02\nicp:\n  robust_kernel: {type: cauchy, scale: 2}\n";
  }
  const auto c = mp::loadMapperConfigYaml((dir / "ok.yaml").string());
  EXPECT_EQ(c.mode, mp::MapperMode::Baseline);
  EXPECT_DOUBLE_EQ(c.map.epsilon, 0.1);
  EXPECT_DOUBLE_EQ(c.penalties.attitude.heading_stddev, 0.02);
  EXPECT_EQ(c.icp.robust_kernel.type, pcl_penalty_icp::RobustKernelType::Cauchy);
  {
    std::ofstream f(dir / "bad.yaml");
    f << "map:\n  epsilon: 0.1\nr_maxx: 50\n";
  }
  try {
    mp::loadMapperConfigYaml((dir / "bad.yaml").string());
    ADD_FAILURE() << "unknown key accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("r_maxx"), std::string::npos) << e.what();
  }
  // The YAML writer round-trips.
  {
    std::ofstream f(dir / "round.yaml");
    f << mp::toYaml(c);
  }
  const auto c2 = mp::loadMapperConfigYaml((dir / "round.yaml").string());
  EXPECT_EQ(c2.mode, c.mode);
  EXPECT_DOUBLE_EQ(c2.map.epsilon, c.map.epsilon);
  mp::MapperConfig bad;
  bad.map.epsilon = -1;
  EXPECT_THROW(mp::Mapper(bad, io::Extrinsics()), std::invalid_argument);
  fs::remove_all(dir);
}

} // namespace
