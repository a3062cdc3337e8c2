# wbc: the whole-body control (swing-foot trajectories, IK, the small dense QP, compensation) and the walking
# controller around the robot interface (estimator, gait, MPC with its fallback chain, safety). Depends on robot, ocp.
find_package(Threads REQUIRED)
solo_add_layer(wbc NOMALLOC
  SOURCES src/swing.cpp src/qp.cpp src/whole_body.cpp src/controller.cpp
  PUBLIC solo::robot solo::ocp Threads::Threads)
