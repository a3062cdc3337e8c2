#include "sim/config.hpp"

#include <gtest/gtest.h>

TEST(SimConfig, TheShippedDefaultFileEqualsTheDefaults) {
  const sim::SimConfig fromFile = robot::config::load<sim::SimConfig>(std::string(SOLO_SIM_CONFIGS_DIR) + "/default.yaml");
  EXPECT_EQ(robot::config::toYaml(fromFile), robot::config::toYaml(sim::SimConfig{}));
}

TEST(SimConfig, PushesParse) {
  const auto c = robot::config::parse<sim::SimConfig>(
      "pushes: [{time: 2.0, duration: 0.1, force: [0, 20, 0]}, {time: 3.0, impulse: [0, 1.5, 0]}]");
  ASSERT_EQ(c.pushes.size(), 2u);
  EXPECT_DOUBLE_EQ(c.pushes[0].force.y(), 20.0);
  EXPECT_DOUBLE_EQ(c.pushes[1].impulse.y(), 1.5);
  EXPECT_DOUBLE_EQ(c.pushes[1].duration, 0.0);
}
