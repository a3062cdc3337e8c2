#include "ocp/config.hpp"

#include <gtest/gtest.h>

#include "ocp/ddp.hpp"
#include "ocp/ipopt_mpc.hpp"

using robot::config::load;
using robot::config::toYaml;

TEST(OcpConfig, TheShippedFilesEqualTheDefaults) {
  const std::string dir = SOLO_OCP_CONFIGS_DIR;
  EXPECT_EQ(toYaml(load<ocp::OcpConfig>(dir + "/default.yaml")), toYaml(ocp::OcpConfig{}));
  EXPECT_EQ(toYaml(load<ocp::DdpSettings>(dir + "/ddp.yaml")), toYaml(ocp::DdpSettings{}));
  EXPECT_EQ(toYaml(load<ocp::IpoptSettings>(dir + "/ipopt.yaml")), toYaml(ocp::IpoptSettings{}));
  EXPECT_EQ(toYaml(load<ocp::AlDdpSettings>(dir + "/al_ddp.yaml")), toYaml(ocp::AlDdpSettings{}));
}

TEST(OcpConfig, BadValuesAreNamed) {
  try {
    robot::config::parse<ocp::OcpConfig>("fz_min: 30\n", "mpc.yaml");
    FAIL();
  } catch (const robot::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mpc.yaml: key 'fz_min' = 30"), std::string::npos) << e.what();
  }
  EXPECT_THROW(robot::config::parse<ocp::OcpConfig>("state_weights: [1, 2]\n"), robot::config::ConfigError);
  EXPECT_THROW(robot::config::parse<ocp::DdpSettings>("max_iteration: 3\n"), robot::config::ConfigError);
  EXPECT_EQ(ocp::parseVariant("footsteps"), ocp::Variant::Footsteps);
  EXPECT_THROW(ocp::parseVariant("quadratic"), std::invalid_argument);
}
