// The emulated master board on a test clock (board time given to cycle()), over loopback: the session,
// the command timeout, bad packets, the injected latency and loss, the sensor packets it answers with.
#include "sim/board_emulator.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "robot/solo12.hpp"

using namespace sim;
using robot::Endpoint;
using robot::UdpSocket;

namespace {

const robot::Model& model() {
  static const robot::Model m = robot::solo12::loadModel();
  return m;
}

BoardConfig quiet() {
  BoardConfig c;
  c.port = 0;  // any free port
  c.sim.noise = NoiseConfig();
  return c;
}

/// The controller's side, played by the test.
struct Controller {
  UdpSocket socket{Endpoint{"127.0.0.1", 0}};
  int boardPort;
  std::uint16_t session = 5;
  std::uint32_t index = 0;

  explicit Controller(int port) : boardPort(port) {}
  wire::CommandBytes packet(double q0, bool enable = true, std::uint8_t timeoutMs = 20) {
    wire::CommandPacket p;
    p.session = session;
    p.index = ++index;
    p.enable = enable;
    p.timeoutMs = timeoutMs;
    p.command.q = robot::solo12::qInit();
    p.command.q[0] = q0;
    p.command.kp.setConstant(3.0);
    p.command.kd.setConstant(0.3);
    wire::CommandBytes b;
    wire::encode(p, b);
    return b;
  }
  void send(const wire::CommandBytes& b) { ASSERT_TRUE(socket.sendTo(Endpoint{"127.0.0.1", boardPort}, b.data(), b.size())); }
  void command(double q0, bool enable = true) { send(packet(q0, enable)); }
  // the sensor packets waiting, decoded
  std::vector<wire::SensorPacket> sensors() {
    std::vector<wire::SensorPacket> out;
    std::array<std::uint8_t, 512> buf{};
    for (long n; (n = socket.receive(buf.data(), buf.size(), 0.0)) >= 0;) {
      wire::SensorPacket p;
      EXPECT_TRUE(wire::decode(buf.data(), static_cast<std::size_t>(n), p));
      out.push_back(p);
    }
    return out;
  }
};

// loopback delivers within the sendto call on Linux; a short pause makes it certain
void settle() { std::this_thread::sleep_for(std::chrono::milliseconds(2)); }

}  // namespace

TEST(BoardEmulator, IsIdleUntilASessionThenAppliesItsNewestCommandAndAnswers) {
  BoardEmulator board(model(), quiet());
  Controller c(board.port());
  board.cycle(0.0);
  EXPECT_EQ(board.state(), BoardState::Idle);
  EXPECT_DOUBLE_EQ(board.simulation().time(), 0.0);  // held still: nothing simulated
  c.command(0.1);
  c.command(0.2);
  settle();
  board.cycle(0.001);
  EXPECT_EQ(board.state(), BoardState::Enabled);
  EXPECT_DOUBLE_EQ(board.applied().q[0], static_cast<float>(0.2));
  EXPECT_EQ(board.lastCommandIndex(), 2u);
  EXPECT_GT(board.simulation().time(), 0.0);
  settle();
  const auto s = c.sensors();
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].session, 5);
  EXPECT_EQ(s[0].lastCommandIndex, 2u);
  EXPECT_TRUE(s[0].enabled);
  EXPECT_NEAR(s[0].sensors.q[3], robot::solo12::qInit()[3], 1e-3);
  c.command(0.0, false);  // the session turns the motors off
  settle();
  board.cycle(0.002);
  EXPECT_EQ(board.state(), BoardState::Disabled);
  EXPECT_DOUBLE_EQ(board.applied().kp.maxCoeff(), 0.0);
  EXPECT_DOUBLE_EQ(board.applied().kd[0], 0.1);
}

TEST(BoardEmulator, DampsAfterTheCommandTimeoutAndOnlyANewSessionReArmsIt) {
  BoardEmulator board(model(), quiet());
  Controller c(board.port());
  c.command(0.1);
  settle();
  board.cycle(0.0);
  double t = 0.0;
  while (board.state() == BoardState::Enabled && t < 0.1) board.cycle(t += 0.001);
  EXPECT_EQ(board.state(), BoardState::TimedOut);
  EXPECT_NEAR(t, 0.021, 1e-9);  // the first cycle past the packet's 20 ms
  EXPECT_EQ(board.stats().timeouts, 1);
  EXPECT_NEAR(board.stats().timeoutLatency, 0.021, 1e-9);
  EXPECT_DOUBLE_EQ(board.applied().kp.maxCoeff(), 0.0);
  c.command(0.3);  // the timed-out session again: refused, still damped
  settle();
  board.cycle(t += 0.001);
  EXPECT_EQ(board.state(), BoardState::TimedOut);
  EXPECT_EQ(board.stats().refused.of(wire::Refusal::Session), 1);
  Controller other(board.port());
  other.session = 6;
  other.command(0.5);  // a new session takes the board
  settle();
  board.cycle(t += 0.001);
  EXPECT_EQ(board.state(), BoardState::Enabled);
  EXPECT_DOUBLE_EQ(board.applied().q[0], static_cast<float>(0.5));
  EXPECT_EQ(board.stats().sessions, 2);
  c.command(0.6);  // and the old one cannot take it back
  settle();
  board.cycle(t += 0.001);
  EXPECT_EQ(board.stats().refused.of(wire::Refusal::Session), 2);
  EXPECT_DOUBLE_EQ(board.applied().q[0], static_cast<float>(0.5));
}

TEST(BoardEmulator, RefusesBadStaleAndReplayedPacketsAndDampsOnABadOneFromItsPeer) {
  BoardEmulator board(model(), quiet());
  Controller c(board.port());
  c.command(0.1);
  settle();
  board.cycle(0.0);
  wire::CommandBytes bad = c.packet(0.9);
  bad[100] ^= 0x01;  // a flipped bit: the CRC fails
  c.send(bad);
  settle();
  board.cycle(0.001);
  EXPECT_EQ(board.stats().refused.of(wire::Refusal::Checksum), 1);
  EXPECT_EQ(board.stats().badPacketCycles, 1);
  EXPECT_DOUBLE_EQ(board.applied().kp.maxCoeff(), 0.0) << "a corrupt link damps for the cycle";
  c.command(0.2);
  settle();
  board.cycle(0.002);
  EXPECT_DOUBLE_EQ(board.applied().q[0], static_cast<float>(0.2));
  UdpSocket stranger(Endpoint{"127.0.0.1", 0});
  ASSERT_TRUE(stranger.sendTo(Endpoint{"127.0.0.1", board.port()}, bad.data(), bad.size()));
  const wire::CommandBytes replay = c.packet(0.7);
  c.send(replay);
  c.send(replay);               // replayed
  c.index -= 3, c.command(0.8);  // stale
  settle();
  board.cycle(0.003);
  EXPECT_DOUBLE_EQ(board.applied().q[0], static_cast<float>(0.7)) << "a stranger's garbage is refused, not obeyed";
  EXPECT_EQ(board.stats().refused.of(wire::Refusal::Stale), 2);
  EXPECT_EQ(board.stats().badPacketCycles, 1);
  EXPECT_EQ(board.stats().commandsAccepted, 3);
}

TEST(BoardEmulator, DelaysDatagramsByItsLatencyAndDropsItsLossFraction) {
  BoardConfig cfg = quiet();
  cfg.latency = 0.002;
  BoardEmulator board(model(), cfg);
  Controller c(board.port());
  c.command(0.1);
  settle();
  board.cycle(0.0);
  EXPECT_EQ(board.state(), BoardState::Idle) << "the command is still on its way";
  board.cycle(0.001);
  EXPECT_EQ(board.state(), BoardState::Idle);
  board.cycle(0.002);
  EXPECT_EQ(board.state(), BoardState::Enabled);
  board.cycle(0.003);
  settle();
  EXPECT_TRUE(c.sensors().empty()) << "the first sensor packet (sent at 2 ms) arrives at 4 ms";
  board.cycle(0.004);
  settle();
  EXPECT_EQ(c.sensors().size(), 1u);

  cfg.latency = 0.0;
  cfg.loss = 0.2;
  BoardEmulator lossy(model(), cfg);
  Controller d(lossy.port());
  double t = 0.0;
  for (int i = 0; i < 1000; ++i, t += 0.001) {
    d.command(0.1);
    settle();
    lossy.cycle(t);
  }
  EXPECT_NEAR(lossy.stats().droppedIn / 1000.0, 0.2, 0.04);
  EXPECT_EQ(lossy.stats().commandsAccepted + lossy.stats().droppedIn, 1000);
  EXPECT_NEAR(static_cast<double>(lossy.stats().packetLoss), static_cast<double>(lossy.stats().droppedIn), 2.0);
  EXPECT_NEAR(lossy.stats().droppedOut / static_cast<double>(lossy.stats().cycles), 0.2, 0.05);
}

TEST(BoardEmulator, ShippedConfigIsTheDefaultsAndBadValuesAreNamed) {
  const auto fromFile = robot::config::load<BoardConfig>(std::string(SOLO_SIM_CONFIGS_DIR) + "/emulator.yaml");
  EXPECT_EQ(robot::config::toYaml(fromFile), robot::config::toYaml(BoardConfig()));
  try {
    robot::config::parse<BoardConfig>("loss: 1.5\n");
    FAIL();
  } catch (const robot::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("loss"), std::string::npos) << e.what();
  }
  EXPECT_THROW(robot::config::parse<BoardConfig>("latency_ms: 2\n"), robot::config::ConfigError);
}
