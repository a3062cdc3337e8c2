#include "robot/config.hpp"

#include <gtest/gtest.h>

#include <fstream>

using namespace robot;

namespace {

struct Inner {
  double gain = 1.0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  template <class V>
  void fields(V& v) {
    v("gain", gain);
    v("offset", offset);
  }
  void validate() const { config::require(gain > 0.0, "gain", gain, "> 0"); }  // the loader adds the path
};

struct Outer {
  std::string name = "default";
  int count = 3;
  bool enabled = false;
  Inner inner;
  std::vector<Inner> list;
  template <class V>
  void fields(V& v) {
    v("name", name);
    v("count", count);
    v("enabled", enabled);
    v("inner", inner);
    v("list", list);
  }
  void validate() const { inner.validate(); }
};

enum class Colour { Red, Green };

}  // namespace

template <>
struct robot::config::EnumNames<Colour> {
  static constexpr std::pair<Colour, const char*> table[] = {{Colour::Red, "red"}, {Colour::Green, "green"}};
};

namespace {

std::string error(const std::string& yaml) {
  try {
    config::parse<Outer>(yaml, "test.yaml");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsStayWhenKeysAreAbsent) {
  const Outer o = config::parse<Outer>("count: 5\ninner: {offset: [1, 2, 3]}\n");
  EXPECT_EQ(o.name, "default");
  EXPECT_EQ(o.count, 5);
  EXPECT_DOUBLE_EQ(o.inner.gain, 1.0);
  EXPECT_TRUE(o.inner.offset.isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(config::parse<Outer>("").list.empty());
}

TEST(Config, ErrorsNameTheFileTheKeyAndTheValue) {
  EXPECT_EQ(error("cont: 5"), "test.yaml: unknown key 'cont' (known here: count, enabled, inner, list, name)");
  EXPECT_EQ(error("inner: {gain: 1, gian: 2}"), "test.yaml: unknown key 'inner.gian' (known here: gain, offset)");
  EXPECT_NE(error("count: many").find("key 'count'"), std::string::npos);
  EXPECT_NE(error("inner: {gain: -2}").find("key 'inner.gain' = -2: must be > 0"), std::string::npos);
  EXPECT_NE(error("inner: {offset: [1, 2]}").find("expected 3 numbers, got 2"), std::string::npos);
  EXPECT_NE(error("list: [{gain: 1}, {gane: 1}]").find("list[1].gane"), std::string::npos);
  EXPECT_NE(error("inner: 3").find("inner"), std::string::npos);
  EXPECT_NE(error("count: [1, 2").find("test.yaml:"), std::string::npos);  // malformed YAML
  // a key given twice (yaml-cpp keeps both and reads the first: the second would be silently ignored)
  EXPECT_EQ(error("count: 1\ncount: 2"), "test.yaml: key 'count' appears twice");
  EXPECT_EQ(error("inner: {gain: 1, gain: 2}"), "test.yaml: key 'inner.gain' appears twice");
}

TEST(Config, SavedConfigLoadsBackIdentically) {
  Outer o;
  o.name = "run 7";
  o.inner.gain = 0.1 + 0.2;  // a value that needs all 17 digits
  o.list = {Inner{2.0, Eigen::Vector3d(1, 0, -1)}};
  const std::string path = ::testing::TempDir() + "/config_roundtrip.yaml";
  config::save(o, path);
  const Outer back = config::load<Outer>(path);
  EXPECT_EQ(back.name, o.name);
  EXPECT_EQ(back.inner.gain, o.inner.gain);
  ASSERT_EQ(back.list.size(), 1u);
  EXPECT_TRUE(back.list[0].offset.isApprox(o.list[0].offset));
  EXPECT_EQ(config::toYaml(back), config::toYaml(o));
  EXPECT_THROW(config::load<Outer>("/nonexistent.yaml"), config::ConfigError);
}

}  // namespace

TEST(Config, EnumNamesAreLookedUpWithoutThrowingAndRefusedNamingTheKey) {
  EXPECT_EQ(config::findName<Colour>("green"), Colour::Green);
  EXPECT_EQ(config::findName<Colour>("blue"), std::nullopt);
  EXPECT_EQ(config::fromName<Colour>("red", "colour"), Colour::Red);
  try {
    (void)config::fromName<Colour>("blue", "colour");
    ADD_FAILURE() << "accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_STREQ(e.what(), "key 'colour' = blue: must be 'red' or 'green'");
  }
  Outer out;
  EXPECT_NO_THROW(config::validate(out));
  out.inner.gain = -1.0;
  try {
    config::validate(out);
    ADD_FAILURE() << "accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("inner.gain"), std::string::npos) << e.what();
  }
}
