#pragma once
// The robot over the network: a RobotInterface that speaks the wire protocol (robot/wire.hpp) over UDP
// to a Solo-12 board or to solo12_board_emulator.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "robot/config.hpp"
#include "robot/udp.hpp"
#include "robot/wire.hpp"

namespace robot {

/// Where the board is and how the link is watched (controller side).
struct LinkConfig {
  std::string boardHost = "127.0.0.1";  ///< IPv4 address of the board (or its emulator)
  int boardPort = 17001;                ///< its UDP port
  int localPort = 0;                    ///< ours (0: any free port)
  int commandTimeoutMs = 20;            ///< sent in every command: the board damps after this long without one
  double linkTimeout = 0.05;            ///< s without a valid sensor packet after which the link counts as lost
  double connectTimeout = 5.0;          ///< s to wait for the board's first sensor packet

  template <class V>
  void fields(V& v) {
    v("board_host", boardHost);
    v("board_port", boardPort);
    v("local_port", localPort);
    v("command_timeout_ms", commandTimeoutMs);
    v("link_timeout", linkTimeout);
    v("connect_timeout", connectTimeout);
  }
  void validate() const {
    config::require(boardPort > 0 && boardPort <= 65535, "board_port", boardPort, "in [1, 65535]");
    try {
      checkEndpoint({boardHost, boardPort});
    } catch (const std::runtime_error& e) {
      throw config::ConfigError("key 'board_host' = " + boardHost + ": " + e.what());
    }
    config::require(localPort >= 0 && localPort <= 65535, "local_port", localPort, "in [0, 65535]");
    config::require(commandTimeoutMs >= 1 && commandTimeoutMs <= 255, "command_timeout_ms", commandTimeoutMs,
                    "in [1, 255] ms (the board must time out: 0, never, is not allowed here)");
    config::require(linkTimeout >= 0.002 && linkTimeout <= 1.0, "link_timeout", linkTimeout, "in [0.002, 1] s");
    config::require(connectTimeout > 0.0 && connectTimeout <= 600.0, "connect_timeout", connectTimeout, "in (0, 600] s");
  }
};

/// What the controller's end of the link counted.
struct LinkStats {
  long sensorPackets = 0;   ///< accepted
  long readsWithoutNew = 0; ///< read() calls that found no new sensor packet (the previous one was reused)
  long commandsSent = 0, sendFailures = 0;
  wire::RefusalCounts refused;
  double longestGap = 0.0;  ///< s between two accepted sensor packets (wall clock)
  /// The board's view, from its latest packet.
  std::uint32_t boardLastCommand = 0;
  std::uint16_t boardPacketLoss = 0;
  bool boardEnabled = false, boardTimedOut = false;
};

/// A RobotInterface over UDP. read() takes every datagram waiting on the socket without blocking and
/// keeps the newest accepted sensor packet (decoded, of our session, newer than the last); send() sends
/// one enabled command packet. Pacing is the caller's (solo12_run's clock): nothing here sleeps except
/// connect(). Wall-clock times: this is the real-time side.
class UdpRobot final : public RobotInterface {
 public:
  using Clock = std::chrono::steady_clock;
  /// Binds the local port; throws std::runtime_error naming it.
  UdpRobot(const LinkConfig& config, double controlPeriod, std::uint16_t session);

  /// Sends disabled commands (the board damps) every control period until the board's first sensor
  /// packet of our session arrives. Throws std::runtime_error naming the board's address after
  /// connect_timeout, or if *stop becomes true.
  void connect(const std::atomic<bool>* stop = nullptr);
  const SensorData& read() override;
  void send(const JointCommand& cmd) override;
  /// A disabled command: the board damps. Safe to call from another thread than send() (the watchdog).
  void sendDisable();
  double controlPeriod() const override { return dt_; }

  /// s since the last accepted sensor packet (at the last read()).
  double sensorAge() const { return sensorAge_; }
  bool linkLost() const { return sensorAge_ > config_.linkTimeout; }
  const LinkStats& stats() const { return stats_; }
  const LinkConfig& config() const { return config_; }
  int localPort() const { return socket_.port(); }

 private:
  bool drain();  // true if a new packet was accepted
  bool sendPacket(const JointCommand& cmd, bool enable, wire::CommandBytes& buffer);  // false: the kernel refused it

  LinkConfig config_;
  double dt_;
  std::uint16_t session_;
  UdpSocket socket_;
  Endpoint board_;
  std::atomic<std::uint32_t> index_{0};
  wire::SequenceFilter filter_;
  wire::SensorPacket packet_;
  SensorData sensors_;
  LinkStats stats_;
  Clock::time_point lastAccepted_{};
  bool connected_ = false;
  double sensorAge_ = 0.0;
  wire::CommandBytes sendBuffer_{}, disableBuffer_{};
  JointCommand disabled_;
  std::array<std::uint8_t, 512> receiveBuffer_{};
};

}  // namespace robot
