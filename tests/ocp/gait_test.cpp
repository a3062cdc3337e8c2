#include "ocp/gait.hpp"

#include <gtest/gtest.h>

using namespace ocp;

TEST(Gait, TrotAlternatesTheDiagonalPairsEveryHalfPeriod) {
  GaitSchedule trot(GaitType::Trot, 24);
  for (int k = 0; k < 12; ++k) EXPECT_EQ(trot.at(k), (Contacts{true, false, false, true})) << k;
  for (int k = 12; k < 24; ++k) EXPECT_EQ(trot.at(k), (Contacts{false, true, true, false})) << k;
  EXPECT_EQ(trot.at(24), trot.at(0));  // periodic
  for (int k = 0; k < 5; ++k) trot.roll();
  EXPECT_EQ(trot.phase(), 5);
  EXPECT_EQ(trot.at(6), (Contacts{true, false, false, true}));
  EXPECT_EQ(trot.at(7), (Contacts{false, true, true, false}));
  EXPECT_EQ(trot.remainingStance(0, 0), 7);  // FL: nodes 5..11 of the pattern
  EXPECT_EQ(trot.remainingStance(1, 0), 0);  // FR in swing
  EXPECT_EQ(trot.phaseLength(0, 0), 12);
  EXPECT_EQ(trot.phaseLength(1, 0), 12);
}

TEST(Gait, EveryPatternHasItsStanceCounts) {
  const std::pair<GaitType, int> expected[] = {
      {GaitType::Static, 4}, {GaitType::Trot, 2}, {GaitType::Walk, 3}};
  for (auto [type, stance] : expected) {
    const GaitSchedule g(type, 24);
    for (int k = 0; k < 24; ++k) EXPECT_EQ(stanceCount(g.at(k)), stance);
  }
  const GaitSchedule walk(GaitType::Walk);
  EXPECT_EQ(walk.at(0), (Contacts{false, true, true, true}));    // FL swings first, then HR, FR, HL
  EXPECT_EQ(walk.at(6), (Contacts{true, true, true, false}));
  EXPECT_EQ(walk.phaseLength(0, 0), 6);
  EXPECT_EQ(walk.phaseLength(0, 6), 18);
}

TEST(Gait, BadNamesAndSizesAreRefused) {
  EXPECT_EQ(parseGait("walk"), GaitType::Walk);
  for (const char* notOffered : {"pace", "bound"}) {
    try {
      parseGait(notOffered);
      FAIL() << notOffered;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("not offered"), std::string::npos) << e.what();
    }
  }
  try {
    parseGait("gallop");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gallop"), std::string::npos);
  }
  EXPECT_THROW(GaitSchedule(GaitType::Trot, 10), std::invalid_argument);
}
