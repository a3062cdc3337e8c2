#include "robot/udp_robot.hpp"

#include <stdexcept>
#include <thread>

namespace robot {

UdpRobot::UdpRobot(const LinkConfig& config, double controlPeriod, std::uint16_t session)
    : config_(config), dt_(controlPeriod), session_(session), socket_(Endpoint{"0.0.0.0", config.localPort}),
      board_{config.boardHost, config.boardPort} {
  config_.validate();
  if (!(dt_ > 0.0)) throw std::invalid_argument("UdpRobot: control period " + std::to_string(dt_) + " s");
  disabled_ = JointCommand::damping(0.0);
}

bool UdpRobot::sendPacket(const JointCommand& cmd, bool enable, wire::CommandBytes& buffer) {
  wire::CommandPacket p;
  p.session = session_;
  p.index = ++index_;  // atomic: the watchdog's packets and the tick's share one sequence
  p.enable = enable;
  p.timeoutMs = static_cast<std::uint8_t>(config_.commandTimeoutMs);
  p.command = cmd;
  wire::encode(p, buffer);
  return socket_.sendTo(board_, buffer.data(), buffer.size());
}

void UdpRobot::connect(const std::atomic<bool>* stop) {
  const auto start = Clock::now();
  auto next = start;
  while (!drain()) {
    if (stop && stop->load()) throw std::runtime_error("interrupted while waiting for the board at " + board_.str());
    if (Clock::now() - start > std::chrono::duration<double>(config_.connectTimeout)) {
      throw std::runtime_error("no sensor packet from the board at " + board_.str() + " within " +
                               std::to_string(config_.connectTimeout) + " s (is solo12_board_emulator or the board running?)");
    }
    if (!sendPacket(disabled_, false, sendBuffer_)) ++stats_.sendFailures;
    next += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(dt_));
    std::this_thread::sleep_until(next);
  }
  connected_ = true;
  sensorAge_ = 0.0;
}

bool UdpRobot::drain() {
  bool fresh = false;
  for (;;) {
    const long n = socket_.receive(receiveBuffer_.data(), receiveBuffer_.size());
    if (n < 0) break;
    wire::Refusal kind;
    if (!wire::decode(receiveBuffer_.data(), static_cast<std::size_t>(n), packet_, nullptr, &kind)) {
      stats_.refused.add(kind);
      continue;
    }
    if (packet_.session != session_) {
      stats_.refused.add(wire::Refusal::Session);
      continue;
    }
    if (!filter_.accept(packet_.session, packet_.index)) {
      stats_.refused.add(wire::Refusal::Stale);
      continue;
    }
    const auto now = Clock::now();
    if (stats_.sensorPackets > 0) {
      stats_.longestGap = std::max(stats_.longestGap, std::chrono::duration<double>(now - lastAccepted_).count());
    }
    lastAccepted_ = now;
    ++stats_.sensorPackets;
    sensors_ = packet_.sensors;
    stats_.boardLastCommand = packet_.lastCommandIndex;
    stats_.boardPacketLoss = packet_.packetLoss;
    stats_.boardEnabled = packet_.enabled;
    stats_.boardTimedOut = packet_.timedOut;
    fresh = true;
  }
  return fresh;
}

const SensorData& UdpRobot::read() {
  if (!connected_) throw std::logic_error("UdpRobot::read before connect()");
  if (!drain()) ++stats_.readsWithoutNew;
  sensorAge_ = std::chrono::duration<double>(Clock::now() - lastAccepted_).count();
  return sensors_;
}

void UdpRobot::send(const JointCommand& cmd) {
  checkCommand(cmd);
  if (!sendPacket(cmd, true, sendBuffer_)) ++stats_.sendFailures;
  ++stats_.commandsSent;
}

void UdpRobot::sendDisable() { sendPacket(disabled_, false, disableBuffer_); }  // its own buffer: may run beside send()

}  // namespace robot
