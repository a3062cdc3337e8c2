// Fuzzing the inputs a user edits: the shipped YAML configs and the URDF, mutated at random (numbers
// replaced by non-finite, huge, negative or non-numeric values, lines deleted or duplicated, the text
// truncated, characters inserted). Each case must end in a clear error of ours (ConfigError,
// ModelError, std::invalid_argument, all naming what is wrong) or in a valid run: never a crash, a
// hang, another exception type or a silent exit.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include "experiments/sweep.hpp"
#include "experiments/walk.hpp"
#include "robot/robot.hpp"
#include "sim/bullet_simulation.hpp"
#include "support/scratch.hpp"

namespace {

/// The fixed seed of the suite, or SOLO_FUZZ_SEED to explore others.
unsigned seed(unsigned fixed) {
  const char* env = std::getenv("SOLO_FUZZ_SEED");
  return env ? static_cast<unsigned>(std::strtoul(env, nullptr, 10)) + fixed : fixed;
}

/// One random edit of a text, described in `what`.
std::string mutate(const std::string& text, std::mt19937& rng, std::string& what) {
  static const char* kValues[] = {".nan", "nan", ".inf", "-.inf", "1e308", "-1e308", "0", "-1", "1e-300",
                                  "123456789", "abc", "\"\"", "[]", "{}", "~", "2147483648", "-0.0", "1e9"};
  std::uniform_int_distribution<int> kind(0, 5);
  auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  std::string out = text;
  switch (kind(rng)) {
    case 0:
    case 1: {  // a number replaced
      static const std::regex number(R"([-+]?[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?)");
      std::vector<std::pair<std::size_t, std::size_t>> spans;
      for (auto it = std::sregex_iterator(text.begin(), text.end(), number); it != std::sregex_iterator(); ++it) {
        spans.emplace_back(it->position(), it->length());
      }
      if (spans.empty()) break;
      const auto [at, length] = spans[pick(spans.size())];
      const std::string value = kValues[pick(std::size(kValues))];
      out = text.substr(0, at) + value + text.substr(at + length);
      what = "number at " + std::to_string(at) + " -> " + value;
      break;
    }
    case 2: {  // a line deleted or duplicated
      std::vector<std::size_t> starts{0};
      for (std::size_t i = 0; i + 1 < text.size(); ++i) {
        if (text[i] == '\n') starts.push_back(i + 1);
      }
      const std::size_t line = pick(starts.size());
      const std::size_t end = line + 1 < starts.size() ? starts[line + 1] : text.size();
      const std::string content = text.substr(starts[line], end - starts[line]);
      const bool duplicate = pick(2) == 0;
      out = text.substr(0, starts[line]) + (duplicate ? content + content : "") + text.substr(end);
      what = std::string(duplicate ? "line duplicated: " : "line deleted: ") + content;
      break;
    }
    case 3: {  // truncated
      const std::size_t at = pick(text.size() + 1);
      out = text.substr(0, at);
      what = "truncated at " + std::to_string(at);
      break;
    }
    case 4: {  // a character inserted
      static const char kChars[] = ":-[]{}#&*!|>'\"%@`,\t\n x0.";
      const std::size_t at = pick(text.size() + 1);
      const char c = kChars[pick(sizeof kChars - 1)];
      out = text.substr(0, at) + c + text.substr(at);
      what = "inserted '" + std::string(1, c) + "' at " + std::to_string(at);
      break;
    }
    default: {  // a key renamed
      const std::size_t at = text.find(':', pick(text.size()));
      if (at == std::string::npos || at == 0) break;
      out = text.substr(0, at) + "x" + text.substr(at);
      what = "key before " + std::to_string(at) + " renamed";
      break;
    }
  }
  return out;
}

/// Runs `body`; an exception of ours is a clear error (its message must not be empty), anything else
/// is a failure naming the case.
template <class F>
bool clearErrorOrRun(const std::string& label, F&& body) {
  try {
    body();
    return true;
  } catch (const robot::config::ConfigError& e) {
    EXPECT_GT(std::string(e.what()).size(), 10u) << label;
  } catch (const robot::ModelError& e) {
    EXPECT_GT(std::string(e.what()).size(), 10u) << label;
  } catch (const std::invalid_argument& e) {
    EXPECT_GT(std::string(e.what()).size(), 10u) << label;
  } catch (const std::exception& e) {
    ADD_FAILURE() << label << ": not a clear error: " << typeid(e).name() << ": " << e.what();
  }
  return false;
}

/// The text as the value of `section` ("a.b": under a: and b:).
std::string nest(const std::string& text, const std::string& section) {
  if (section.empty()) return text;
  std::string out, indent;
  std::stringstream keys(section);
  for (std::string key; std::getline(keys, key, '.'); indent += "  ") out += indent + key + ":\n";
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) out += indent + line + "\n";
  return out;
}

/// A valid walk config: the controller and Bullet built and stepped for 60 ticks with a 20 ms hold,
/// so that the MPC plans a few times.
void shortRun(experiments::WalkConfig config, const robot::Model& model) {
  config.controller.hold = 0.02;
  sim::BulletSimulation sim(model, config.sim);
  wbc::Controller controller(model, config.controller, config.profile());
  for (int k = 0; k < 60; ++k) controller.step(sim);
}

TEST(Fuzz, MutatedConfigsGiveAClearErrorOrAValidRun) {
  const robot::Model model = robot::solo12::loadModel();
  const std::string configs = SOLO_EXPERIMENTS_CONFIGS_DIR;
  const std::string source = configs + "/../..";
  // each shipped config, read as the section of the walk config it configures
  const std::vector<std::pair<std::string, std::string>> files = {
      {configs + "/walk.yaml", ""},
      {source + "/wbc/configs/controller.yaml", "controller"},
      {source + "/ocp/configs/default.yaml", "controller.ocp"},
      {source + "/ocp/configs/ddp.yaml", "controller.ddp"},
      {source + "/ocp/configs/ipopt.yaml", "controller.ipopt"},
      {source + "/ocp/configs/al_ddp.yaml", "controller.al_ddp"},
      {source + "/sim/configs/default.yaml", "sim"},
  };
  std::mt19937 rng(seed(20261216));
  int cases = 0, errors = 0, runs = 0;
  for (const auto& [path, section] : files) {
    const std::string text = testing_support::readText(path);
    ASSERT_FALSE(text.empty()) << path;
    for (int i = 0; i < 400; ++i, ++cases) {
      std::string what;
      std::string mutated = mutate(text, rng, what);
      mutated = nest(mutated, section);
      const std::string label = path + " (" + what + ")";
      experiments::WalkConfig config;
      const bool parsed = clearErrorOrRun(label, [&] { config = robot::config::parse<experiments::WalkConfig>(mutated, path); });
      if (!parsed) {
        ++errors;
        continue;
      }
      if (clearErrorOrRun(label + " [run]", [&] { shortRun(config, model); })) ++runs;
      else ++errors;
    }
  }
  std::printf("%d mutated configs: %d clear errors, %d valid short runs\n", cases, errors, runs);
  EXPECT_EQ(errors + runs, cases);
  EXPECT_GT(errors, cases / 10);  // the mutations do reach the checks
  EXPECT_GT(runs, cases / 10);
}

TEST(Fuzz, MutatedSweepFilesGiveAClearErrorOrASweep) {
  // a sweep that loads has every one of its runs' configs resolved and validated
  const std::string path = testing_support::scratchPath("fuzz-sweep.yaml");
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::mt19937 rng(seed(7));
  int cases = 0, errors = 0, sweeps = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(SOLO_EXPERIMENTS_CONFIGS_DIR) + "/sweeps")) {
    const std::string text = testing_support::readText(entry.path().string());
    for (int i = 0; i < 150; ++i, ++cases) {
      std::string what;
      {
        std::ofstream out(path);
        out << mutate(text, rng, what);
      }
      if (clearErrorOrRun(entry.path().filename().string() + " (" + what + ")", [&] { (void)experiments::Sweep::load(path); })) {
        ++sweeps;
      } else {
        ++errors;
      }
    }
  }
  std::filesystem::remove(path);
  std::printf("%d mutated sweep files: %d clear errors, %d sweeps\n", cases, errors, sweeps);
  EXPECT_EQ(errors + sweeps, cases);
  EXPECT_GT(errors, cases / 10);
}

TEST(Fuzz, MutatedUrdfsGiveAClearErrorOrAValidModel) {
  const std::string text = testing_support::readText(robot::solo12::defaultUrdfPath());
  ASSERT_FALSE(text.empty());
  const std::string path = testing_support::scratchPath("fuzz.urdf");
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::mt19937 rng(seed(12));
  int cases = 0, errors = 0, models = 0;
  for (int i = 0; i < 1500; ++i, ++cases) {
    std::string what;
    {
      std::ofstream out(path);
      out << mutate(text, rng, what);
    }
    const std::string label = "urdf (" + what + ")";
    if (clearErrorOrRun(label, [&] {
          const robot::Model model = robot::solo12::loadModel(path);
          // a model that loads is usable: the dynamics and a Bullet step
          robot::Data data(model);
          const robot::ConfigVector q = robot::solo12::standingConfiguration(model, robot::solo12::qInit());
          (void)robot::crba(model, data, q);
          sim::BulletSimulation sim(model, sim::SimConfig{});
          sim.send(robot::JointCommand::damping(0.1));
        })) {
      ++models;
    } else {
      ++errors;
    }
  }
  std::filesystem::remove(path);
  std::printf("%d mutated URDFs: %d clear errors, %d valid models\n", cases, errors, models);
  EXPECT_EQ(errors + models, cases);
  EXPECT_GT(errors, cases / 10);
}

}  // namespace
