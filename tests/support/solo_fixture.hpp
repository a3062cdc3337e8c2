#pragma once
#include <gtest/gtest.h>

#include "robot/robot.hpp"

/// Loads the project's Solo-12 once per test suite; random states per test.
class SoloTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = new robot::Model(robot::solo12::loadModel()); }
  static void TearDownTestSuite() {
    delete model_;
    model_ = nullptr;
  }
  const robot::Model& model() const { return *model_; }
  robot::ConfigVector randomQ(unsigned seed) const { return robot::randomConfiguration(*model_, seed); }
  Eigen::VectorXd randomV(unsigned seed) const {
    std::srand(seed);
    return Eigen::VectorXd::Random(model_->nv);
  }

 private:
  static inline robot::Model* model_ = nullptr;
};
