// The controller's end of the network link over loopback: the socket, and UdpRobot against a board
// played by the test (its packets built with the wire protocol, good and bad).
#include "robot/udp_robot.hpp"

#include <gtest/gtest.h>

#include <thread>

using namespace robot;

namespace {

struct FakeBoard {
  UdpSocket socket{Endpoint{"127.0.0.1", 0}};
  Endpoint controller;
  std::uint32_t index = 0;

  // Waits for one command packet; records where it came from.
  wire::CommandPacket receiveCommand() {
    std::array<std::uint8_t, 512> buf{};
    wire::CommandPacket p;
    for (int tries = 0; tries < 200; ++tries) {
      const long n = socket.receive(buf.data(), buf.size(), 0.05, &controller);
      if (n > 0 && wire::decode(buf.data(), static_cast<std::size_t>(n), p)) return p;
    }
    ADD_FAILURE() << "no command packet arrived";
    return p;
  }
  wire::SensorBytes sensors(std::uint16_t session, double q0, std::uint32_t at = 0) {
    wire::SensorPacket p;
    p.session = session;
    p.index = at ? at : ++index;
    p.sensors.q[0] = q0;
    p.enabled = true;
    wire::SensorBytes b;
    wire::encode(p, b);
    return b;
  }
  void send(const wire::SensorBytes& b) { ASSERT_TRUE(socket.sendTo(controller, b.data(), b.size())); }
};

LinkConfig linkTo(const FakeBoard& board) {
  LinkConfig c;
  c.boardPort = board.socket.port();
  c.connectTimeout = 2.0;
  return c;
}

}  // namespace

TEST(UdpSocket, SendsAndReceivesOverLoopbackAndNamesBadAddresses) {
  UdpSocket a(Endpoint{"127.0.0.1", 0}), b(Endpoint{"127.0.0.1", 0});
  EXPECT_GT(a.port(), 0);
  const std::uint8_t hello[3] = {1, 2, 3};
  ASSERT_TRUE(a.sendTo(Endpoint{"127.0.0.1", b.port()}, hello, 3));
  std::uint8_t buf[8];
  Endpoint from;
  EXPECT_EQ(b.receive(buf, sizeof buf, 1.0, &from), 3);
  EXPECT_EQ(from.port, a.port());
  EXPECT_EQ(buf[2], 3);
  EXPECT_EQ(b.receive(buf, sizeof buf), -1);  // nothing waiting: no block
  try {
    UdpSocket bad(Endpoint{"localhost", 0});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'localhost' is not an IPv4 address"), std::string::npos) << e.what();
  }
  try {
    UdpSocket taken(Endpoint{"127.0.0.1", a.port()});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot bind UDP 127.0.0.1:" + std::to_string(a.port())), std::string::npos) << e.what();
  }
}

TEST(UdpRobot, ConnectsSendsCommandsAndKeepsTheNewestAcceptedSensorPacket) {
  FakeBoard board;
  UdpRobot robot(linkTo(board), 0.001, 0x4242);
  std::thread answer([&] {
    const wire::CommandPacket first = board.receiveCommand();  // connect() asks with disabled commands
    EXPECT_FALSE(first.enable);
    EXPECT_EQ(first.session, 0x4242);
    EXPECT_EQ(first.timeoutMs, 20);
    board.send(board.sensors(0x4242, 0.1));
  });
  robot.connect();
  answer.join();
  EXPECT_DOUBLE_EQ(robot.read().q[0], static_cast<float>(0.1));

  board.send(board.sensors(0x4242, 0.2));
  board.send(board.sensors(0x4242, 0.3));  // two arrived: the newer is kept
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_FLOAT_EQ(static_cast<float>(robot.read().q[0]), 0.3f);
  EXPECT_EQ(robot.stats().sensorPackets, 3);
  EXPECT_EQ(robot.read().q[0], robot.read().q[0]);  // nothing new: the last one again, counted
  EXPECT_EQ(robot.stats().readsWithoutNew, 3);  // the first read after connect() found nothing newer either

  JointCommand cmd = JointCommand::damping(0.2);
  cmd.q[5] = 0.7;
  robot.send(cmd);
  wire::CommandPacket p = board.receiveCommand();
  for (int i = 0; i < 100 && !p.enable; ++i) p = board.receiveCommand();  // (connect()'s extra disabled requests first)
  EXPECT_TRUE(p.enable);
  EXPECT_FLOAT_EQ(static_cast<float>(p.command.q[5]), 0.7f);
  EXPECT_FLOAT_EQ(static_cast<float>(p.command.kd[0]), 0.2f);
  cmd.kp[0] = -1.0;
  EXPECT_THROW(robot.send(cmd), std::invalid_argument);  // never sent
}

TEST(UdpRobot, RefusesCorruptForeignAndStalePacketsAndCountsThemByKind) {
  FakeBoard board;
  UdpRobot robot(linkTo(board), 0.001, 7);
  std::thread answer([&] {
    board.receiveCommand();
    board.send(board.sensors(7, 0.1, 100));
  });
  robot.connect();
  answer.join();
  wire::SensorBytes corrupt = board.sensors(7, 0.9, 101);
  corrupt[40] ^= 0x10;
  board.send(corrupt);
  board.send(board.sensors(8, 0.9, 102));  // another session
  board.send(board.sensors(7, 0.9, 100));  // replayed
  board.send(board.sensors(7, 0.9, 99));   // stale
  const std::uint8_t junk[5] = {1, 2, 3, 4, 5};
  ASSERT_TRUE(board.socket.sendTo(board.controller, junk, 5));
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_FLOAT_EQ(static_cast<float>(robot.read().q[0]), 0.1f);  // none applied
  const wire::RefusalCounts& r = robot.stats().refused;
  EXPECT_EQ(r.total(), 5);
  EXPECT_EQ(r.of(wire::Refusal::Checksum), 1);
  EXPECT_EQ(r.of(wire::Refusal::Session), 1);
  EXPECT_EQ(r.of(wire::Refusal::Stale), 2);
  EXPECT_EQ(r.of(wire::Refusal::Size), 1);
  EXPECT_NE(r.json().find("\"checksum\": 1"), std::string::npos);
}

TEST(UdpRobot, ReportsTheLinkLostWhenTheBoardFallsSilentAndNamesAnAbsentBoard) {
  FakeBoard board;
  LinkConfig c = linkTo(board);
  c.linkTimeout = 0.005;
  UdpRobot robot(c, 0.001, 9);
  std::thread answer([&] {
    board.receiveCommand();
    board.send(board.sensors(9, 0.0));
  });
  robot.connect();
  answer.join();
  robot.read();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // ages only grow: safe under any load
  robot.read();
  EXPECT_TRUE(robot.linkLost());
  EXPECT_GE(robot.sensorAge(), 0.02);

  LinkConfig nobody = linkTo(board);
  nobody.connectTimeout = 0.05;
  UdpRobot lonely(nobody, 0.001, 10);
  try {
    lonely.connect();
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no sensor packet from the board at 127.0.0.1:" + std::to_string(board.socket.port())),
              std::string::npos) << e.what();
  }
  LinkConfig bad = linkTo(board);
  bad.commandTimeoutMs = 0;
  EXPECT_THROW(UdpRobot(bad, 0.001, 1), config::ConfigError);
}
