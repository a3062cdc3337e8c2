#pragma once
// The Solo-12's master board, emulated: the Bullet simulation on the far end of the wire protocol
// (robot/wire.hpp) over UDP, with the board's behaviour and an injectable link (latency, jitter, loss).
#include <cstdint>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "robot/udp.hpp"
#include "robot/wire.hpp"
#include "sim/bullet_simulation.hpp"

namespace sim {

namespace wire = robot::wire;

/// The emulated board and its link. Defaults: emulator.yaml of solo12_board_emulator (Solo-12 sensors).
struct BoardConfig {
  std::string host = "127.0.0.1";  ///< address to listen on
  int port = 17001;                ///< UDP port (0: any free one)
  double latency = 0.0;            ///< s added to every datagram, each direction
  double jitter = 0.0;             ///< s: a further uniform [0, jitter] per datagram (reorders them)
  double loss = 0.0;               ///< fraction of datagrams dropped, each direction
  int seed = 1;                    ///< of the link's draws
  double dampingKd = 0.1;          ///< N·m·s/rad of the board's damping mode (Kp = 0, no feed-forward)
  SimConfig sim = solo12Sensors();

  static SimConfig solo12Sensors() {
    SimConfig s;
    s.noise = NoiseConfig::solo12();
    return s;
  }
  template <class V>
  void fields(V& v) {
    v("host", host);
    v("port", port);
    v("latency", latency);
    v("jitter", jitter);
    v("loss", loss);
    v("seed", seed);
    v("damping_kd", dampingKd);
    v("sim", sim);
  }
  void validate() const {
    require(port >= 0 && port <= 65535, "port", port, "in [0, 65535] (0: any free port)");
    try {
      robot::checkEndpoint({host, port});
    } catch (const std::runtime_error& e) {
      throw robot::config::ConfigError("key 'host' = " + host + ": " + e.what());
    }
    require(latency >= 0.0 && latency <= 1.0, "latency", latency, "in [0, 1] s");
    require(jitter >= 0.0 && jitter <= 1.0, "jitter", jitter, "in [0, 1] s");
    require(loss >= 0.0 && loss < 1.0, "loss", loss, "in [0, 1)");
    require(dampingKd >= 0.0, "damping_kd", dampingKd, ">= 0");
    sim.validate();
  }
};

/// Idle: no session yet, the robot held still (on its stand: the simulation does not run). Enabled:
/// the session's latest command applied. Disabled: the session asked for the motors off (damping).
/// TimedOut: no valid command within the session's timeout; damping until a new session arrives.
enum class BoardState { Idle, Enabled, Disabled, TimedOut };
const char* toString(BoardState s);

/// What the board counted.
struct BoardStats {
  long cycles = 0;                   ///< 1 ms board cycles run
  long datagramsIn = 0;              ///< received (before the injected loss)
  long droppedIn = 0, droppedOut = 0;  ///< injected loss, each direction
  long commandsAccepted = 0;         ///< decoded, of the session, newer than the last
  wire::RefusalCounts refused;
  long badPacketCycles = 0;          ///< cycles damped because the session's peer sent a bad packet
  long sensorsSent = 0;
  long enabledCycles = 0;
  long sessions = 0;                 ///< sessions adopted
  std::uint16_t packetLoss = 0;      ///< command indices found missing (wraps)
  long timeouts = 0;
  double timeoutLatency = 0.0;       ///< largest s from the last valid command to damping (timeouts)
  bool fell = false;                 ///< base below 0.1 m or tilted over 0.8 rad while enabled
  double fellAt = 0.0;               ///< board time (s)
  double minHeight = 0.0;            ///< lowest base height while enabled (m)
};

/// The board: every cycle(now), (1) takes the datagrams waiting on its socket, drops `loss` of them and
/// delays the rest by latency + U(0, jitter); (2) decodes those due: a packet that fails decoding, of
/// another session or not newer than the last accepted is refused, counted and never applied; a bad
/// packet from the session's own peer also damps this cycle (the link is corrupt); (3) applies the
/// newest accepted command, or damps when disabled, timed out or before any (the robot held still
/// while Idle); (4) steps the simulation one control period; (5) sends a sensor packet to the session's
/// peer (through the same injected link). A session is adopted from its first valid command; another
/// session is refused until this one has timed out. Board time is the caller's (`now`, s): paced at real
/// time by solo12_board_emulator, by a test clock in the tests.
class BoardEmulator {
 public:
  BoardEmulator(const robot::Model& model, const BoardConfig& config);
  ~BoardEmulator();

  int port() const { return socket_.port(); }
  void cycle(double now);

  BoardState state() const { return state_; }
  const BoardStats& stats() const { return stats_; }
  const robot::JointCommand& applied() const { return applied_; }
  const BulletSimulation& simulation() const { return simulation_; }
  /// The index of the newest accepted command (0: none).
  std::uint32_t lastCommandIndex() const { return filter_.last(); }

 private:
  struct Datagram {
    double due = 0.0;
    long size = 0;
    robot::Endpoint from;
    std::array<std::uint8_t, 512> bytes{};
  };
  bool delivered(std::mt19937& rng, long& dropped);
  void schedule(std::vector<Datagram>& queue, double now, const std::uint8_t* data, long n, const robot::Endpoint& from);
  template <class F>
  void takeDue(std::vector<Datagram>& queue, double now, F&& use);
  void receive(double now);
  void handle(const Datagram& d, double now, bool& badFromPeer);
  void sendSensors(double now);

  BoardConfig config_;
  BulletSimulation simulation_;
  robot::UdpSocket socket_;
  std::mt19937 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::vector<Datagram> inbound_, outbound_;
  std::array<std::uint8_t, 512> buffer_{};
  robot::Endpoint from_, peer_;  // the last datagram's sender; the session's
  BoardState state_ = BoardState::Idle;
  BoardStats stats_;
  wire::SequenceFilter filter_;
  std::uint16_t session_ = 0;
  std::uint8_t timeoutMs_ = 0;
  double lastValid_ = 0.0;
  wire::CommandPacket command_;
  robot::JointCommand applied_;
  std::uint32_t sensorIndex_ = 0;
};

}  // namespace sim
