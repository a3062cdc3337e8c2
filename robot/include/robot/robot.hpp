#pragma once
/// The robot layer: Solo-12 model from URDF, rigid-body algorithms, robot facts.
#include "robot/algorithms.hpp"
#include "robot/data.hpp"
#include "robot/model.hpp"
#include "robot/solo12.hpp"
#include "robot/spatial.hpp"
