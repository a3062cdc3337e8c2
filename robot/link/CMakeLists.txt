# link: the wire protocol between the controller and a Solo-12 board (robot/wire.hpp), its UDP transport
# (robot/udp.hpp) and UdpRobot, a robot::RobotInterface over it (robot/udp_robot.hpp). POSIX sockets.
solo_add_layer(link
  SOURCES src/wire.cpp src/udp.cpp src/udp_robot.cpp
  PUBLIC solo::robot solo::config Threads::Threads)
