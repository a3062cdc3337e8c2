#include "robot/model.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

#include "robot/robot.hpp"
#include "support/solo_fixture.hpp"

using namespace robot;

namespace {

std::string soloUrdfText() {
  std::ifstream in(solo12::defaultUrdfPath());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The error message of parsing `xml`, which must fail.
std::string parseError(const std::string& xml, const std::string& source = "broken.urdf") {
  try {
    parseUrdfModel(xml, source);
  } catch (const ModelError& e) {
    return e.what();
  }
  ADD_FAILURE() << "parsing did not fail";
  return {};
}

std::string replaceOnce(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

using ModelTest = SoloTest;

TEST_F(ModelTest, DimensionsAndJointOrder) {
  EXPECT_EQ(model().nq, 19);
  EXPECT_EQ(model().nv, 18);
  EXPECT_EQ(model().njoints(), 12);
  EXPECT_EQ(model().nbodies(), 13);
  const std::vector<std::string> expected = {"FL_HAA", "FL_HFE", "FL_KFE", "FR_HAA", "FR_HFE", "FR_KFE",
                                             "HL_HAA", "HL_HFE", "HL_KFE", "HR_HAA", "HR_HFE", "HR_KFE"};
  EXPECT_EQ(model().jointNames, expected);
  for (int j = 0; j < 12; ++j) {
    const Body& b = model().bodies[j + 1];
    EXPECT_EQ(b.jointName, expected[j]);
    EXPECT_EQ(b.idxQ, 7 + j);
    EXPECT_EQ(b.idxV, 6 + j);
    EXPECT_EQ(b.type, j % 3 == 0 ? JointType::RevoluteX : JointType::RevoluteY);
  }
}

TEST_F(ModelTest, MassAndLimitsFromTheUrdf) {
  EXPECT_NEAR(model().mass, 2.50000279, 1e-10);
  const Eigen::Vector3d lower(-1.1, -1.3, -2.6), upper(1.1, 2.05, 2.6);
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_TRUE(model().lowerPositionLimit.segment<3>(3 * leg).isApprox(lower));
    EXPECT_TRUE(model().upperPositionLimit.segment<3>(3 * leg).isApprox(upper));
  }
  EXPECT_TRUE((model().velocityLimit.array() == 80.0).all());
  EXPECT_TRUE((model().effortLimit.array() == 2.5).all());
}

TEST_F(ModelTest, FramesForEveryLinkAndTheFeetMergedIntoTheLowerLegs) {
  for (const std::string& leg : solo12::kLegNames) {
    for (const char* link : {"_SHOULDER", "_UPPER_LEG", "_LOWER_LEG", "_FOOT"}) {
      EXPECT_TRUE(model().hasFrame(leg + link)) << leg + link;
    }
    const Frame& foot = model().frames[model().frameId(leg + "_FOOT")];
    EXPECT_EQ(foot.type, FrameType::Fixed);
    EXPECT_EQ(model().bodies[foot.body].name, leg + "_LOWER_LEG");
  }
  EXPECT_TRUE(model().hasFrame("base_link"));
  EXPECT_THROW(model().frameId("NO_SUCH_FRAME"), ModelError);
  try {
    model().frameId("NO_SUCH_FRAME");
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("NO_SUCH_FRAME"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("solo12.urdf"), std::string::npos);
  }
}

TEST_F(ModelTest, CollisionShapesFromTheUrdf) {
  int spheres = 0, boxes = 0, cylinders = 0;
  for (const CollisionShape& c : model().collisions) {
    switch (c.type) {
      case CollisionShape::Type::Sphere: {
        ++spheres;
        EXPECT_DOUBLE_EQ(c.size.x(), solo12::kFootRadius);
        // centred on the foot frame, attached to the lower leg
        const Frame& foot = model().frames[model().frameId(c.link)];
        EXPECT_EQ(c.body, foot.body);
        EXPECT_TRUE(c.placement.p.isApprox(foot.placement.p));
        break;
      }
      case CollisionShape::Type::Box:
        ++boxes;
        EXPECT_EQ(c.body, 0);
        EXPECT_TRUE(c.size.isApprox(Vector3(0.448, 0.219, 0.053)));
        break;
      case CollisionShape::Type::Cylinder: ++cylinders; break;
    }
  }
  EXPECT_EQ(spheres, 4);
  EXPECT_EQ(boxes, 1);
  EXPECT_EQ(cylinders, 8);
}

TEST(ModelErrors, MissingFile) {
  try {
    loadUrdfModel("/nonexistent/robot.urdf");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
}

TEST(ModelErrors, MalformedXml) {
  const std::string text = soloUrdfText();
  const std::string msg = parseError(text.substr(0, text.size() / 2));
  EXPECT_NE(msg.find("broken.urdf"), std::string::npos) << msg;
  EXPECT_NE(msg.find("malformed XML"), std::string::npos) << msg;
  EXPECT_TRUE(std::regex_search(msg, std::regex(R"(broken\.urdf:\d+:\d+:)"))) << msg;  // file:line:column
  EXPECT_NE(parseError("this is not xml <<<").find("broken.urdf"), std::string::npos);
}

TEST(ModelErrors, UnsupportedJointType) {
  const std::string xml = replaceOnce(soloUrdfText(), R"(<joint name="HL_KFE" type="revolute">)",
                                      R"(<joint name="HL_KFE" type="prismatic">)");
  const std::string msg = parseError(xml);
  EXPECT_NE(msg.find("HL_KFE"), std::string::npos) << msg;
  EXPECT_NE(msg.find("prismatic"), std::string::npos) << msg;
}

TEST(ModelErrors, LinkWithoutInertia) {
  const std::string text = soloUrdfText();
  const std::regex inertial(R"((<link name="FR_UPPER_LEG">)\s*<inertial>[\s\S]*?</inertial>)");
  const std::string xml = std::regex_replace(text, inertial, "$1", std::regex_constants::format_first_only);
  ASSERT_NE(xml, text);
  const std::string msg = parseError(xml);
  EXPECT_NE(msg.find("FR_UPPER_LEG"), std::string::npos) << msg;
  EXPECT_NE(msg.find("inertial"), std::string::npos) << msg;
}

TEST(ModelErrors, SecondRoot) {
  const std::string xml = replaceOnce(soloUrdfText(), "</robot>", R"(<link name="stray_link"/></robot>)");
  const std::string msg = parseError(xml);
  EXPECT_NE(msg.find("root"), std::string::npos) << msg;
  EXPECT_NE(msg.find("broken.urdf"), std::string::npos) << msg;
}

TEST(ModelErrors, NonPhysicalInertia) {
  const std::string negativeMass =
      replaceOnce(soloUrdfText(), R"(<mass value="0.03070001"/>)", R"(<mass value="-0.03070001"/>)");
  EXPECT_NE(parseError(negativeMass).find("mass"), std::string::npos);
  const std::string indefinite = replaceOnce(soloUrdfText(), R"(ixx="0.00578574")", R"(ixx="-0.00578574")");
  const std::string msg = parseError(indefinite);
  EXPECT_NE(msg.find("base_link"), std::string::npos) << msg;
  EXPECT_NE(msg.find("positive definite"), std::string::npos) << msg;
}

TEST(ModelErrors, NotASolo) {
  // A valid URDF of another robot loads as a Model but not as a Solo-12.
  const std::string arm = R"(<robot name="arm">
    <link name="a"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
    <link name="b"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
    <joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 2"/></joint>
  </robot>)";
  const Model m = parseUrdfModel(arm, "arm.urdf");
  EXPECT_EQ(m.njoints(), 1);
  EXPECT_EQ(m.bodies[1].type, JointType::RevoluteZ);  // axis normalised
  const std::string path = ::testing::TempDir() + "/arm.urdf";
  std::ofstream(path) << arm;
  EXPECT_THROW(solo12::loadModel(path), ModelError);
}

}  // namespace
