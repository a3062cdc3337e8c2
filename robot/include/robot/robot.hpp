#pragma once
/// The robot layer: Solo-12 model from URDF, rigid-body algorithms, robot facts, the robot interface,
/// the state estimator and the strict YAML config machinery.
#include "robot/algorithms.hpp"
#include "robot/config.hpp"
#include "robot/data.hpp"
#include "robot/estimator.hpp"
#include "robot/interface.hpp"
#include "robot/model.hpp"
#include "robot/solo12.hpp"
#include "robot/spatial.hpp"
#include "robot/statics.hpp"
