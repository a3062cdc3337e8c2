#include "sim/board_emulator.hpp"

#include <algorithm>
#include <cmath>

namespace sim {

const char* toString(BoardState s) {
  switch (s) {
    case BoardState::Idle: return "idle";
    case BoardState::Enabled: return "enabled";
    case BoardState::Disabled: return "disabled";
    case BoardState::TimedOut: return "timed out";
  }
  return "?";
}

namespace {
constexpr std::size_t kQueueCapacity = 4096;  // datagrams in flight in one direction
}

BoardEmulator::BoardEmulator(const robot::Model& model, const BoardConfig& config)
    : config_(config),
      simulation_(model, config.sim),
      socket_(robot::Endpoint{config.host, config.port}),
      rng_(static_cast<unsigned>(config.seed)) {
  config_.validate();
  inbound_.reserve(kQueueCapacity);
  outbound_.reserve(kQueueCapacity);
  applied_ = robot::JointCommand::damping(config_.dampingKd);
}

BoardEmulator::~BoardEmulator() = default;

bool BoardEmulator::delivered(std::mt19937& rng, long& dropped) {
  if (config_.loss > 0.0 && uniform_(rng) < config_.loss) {
    ++dropped;
    return false;
  }
  return true;
}

void BoardEmulator::schedule(std::vector<Datagram>& queue, double now, const std::uint8_t* data, long n,
                             const robot::Endpoint& from) {
  if (queue.size() >= kQueueCapacity) return;  // a flood: the link's buffer is full, the datagram is lost
  Datagram d;
  d.due = now + config_.latency + (config_.jitter > 0.0 ? config_.jitter * uniform_(rng_) : 0.0);
  d.size = n;
  d.from = from;
  std::copy_n(data, std::min<std::size_t>(static_cast<std::size_t>(n), d.bytes.size()), d.bytes.begin());
  queue.push_back(d);
}

template <class F>
void BoardEmulator::takeDue(std::vector<Datagram>& queue, double now, F&& use) {
  // the due datagrams in the order they arrive at the other end (jitter reorders them), then gone
  const auto due = std::stable_partition(queue.begin(), queue.end(), [now](const Datagram& d) { return d.due <= now; });
  std::stable_sort(queue.begin(), due, [](const Datagram& a, const Datagram& b) { return a.due < b.due; });
  for (auto it = queue.begin(); it != due; ++it) use(*it);
  queue.erase(queue.begin(), due);
}

void BoardEmulator::receive(double now) {
  for (;;) {
    const long n = socket_.receive(buffer_.data(), buffer_.size(), 0.0, &from_);
    if (n < 0) break;
    ++stats_.datagramsIn;
    if (delivered(rng_, stats_.droppedIn)) schedule(inbound_, now, buffer_.data(), n, from_);
  }
}

void BoardEmulator::handle(const Datagram& d, double now, bool& badFromPeer) {
  const bool fromPeer = state_ != BoardState::Idle && d.from.host == peer_.host && d.from.port == peer_.port;
  wire::CommandPacket p;  // a truncated datagram (over 512 bytes) fails decode's size check before any read
  wire::Refusal kind;
  if (!wire::decode(d.bytes.data(), static_cast<std::size_t>(d.size), p, nullptr, &kind)) {
    stats_.refused.add(kind);
    badFromPeer = badFromPeer || fromPeer;
    return;
  }
  // a timed-out session is over (its robot has sagged: a late command must not stiffen it again)
  const bool newSession = state_ == BoardState::Idle || (state_ == BoardState::TimedOut && p.session != session_);
  if (!newSession && (p.session != session_ || state_ == BoardState::TimedOut)) {
    stats_.refused.add(wire::Refusal::Session);
    return;
  }
  if (newSession) filter_.reset();
  const std::uint32_t previous = filter_.last();
  if (!filter_.accept(p.session, p.index)) {
    stats_.refused.add(wire::Refusal::Stale);
    return;
  }
  if (newSession) {
    session_ = p.session;
    ++stats_.sessions;
    stats_.packetLoss = 0;
  } else {
    stats_.packetLoss = static_cast<std::uint16_t>(stats_.packetLoss + (p.index - previous - 1));
  }
  peer_ = d.from;
  ++stats_.commandsAccepted;
  command_ = p;
  timeoutMs_ = p.timeoutMs;
  lastValid_ = now;
  state_ = p.enable ? BoardState::Enabled : BoardState::Disabled;
  badFromPeer = false;  // a valid command after the bad packet: the link works
}

void BoardEmulator::cycle(double now) {
  ++stats_.cycles;
  receive(now);
  bool badFromPeer = false;
  takeDue(inbound_, now, [&](const Datagram& d) { handle(d, now, badFromPeer); });

  if (state_ == BoardState::Enabled && timeoutMs_ > 0 && now - lastValid_ > 1e-3 * timeoutMs_ + 1e-9) {
    state_ = BoardState::TimedOut;
    ++stats_.timeouts;
    stats_.timeoutLatency = std::max(stats_.timeoutLatency, now - lastValid_);
  }
  if (state_ == BoardState::Idle) return;  // held still: nothing simulated, nothing to answer to

  const bool enabled = state_ == BoardState::Enabled && !badFromPeer;
  if (state_ == BoardState::Enabled && badFromPeer) ++stats_.badPacketCycles;
  applied_ = enabled ? command_.command : robot::JointCommand::damping(config_.dampingKd);
  simulation_.send(applied_);
  if (enabled) {
    ++stats_.enabledCycles;
    const GroundTruth& gt = simulation_.groundTruth();
    const Eigen::Quaterniond q(gt.q[6], gt.q[3], gt.q[4], gt.q[5]);
    const double tilt = std::acos(std::clamp(q.toRotationMatrix()(2, 2), -1.0, 1.0));
    stats_.minHeight = stats_.enabledCycles == 1 ? gt.q[2] : std::min(stats_.minHeight, gt.q[2]);
    if (!stats_.fell && (gt.q[2] < 0.1 || tilt > 0.8)) {
      stats_.fell = true;
      stats_.fellAt = now;
    }
  }
  sendSensors(now);
}

void BoardEmulator::sendSensors(double now) {
  wire::SensorPacket p;
  p.session = session_;
  p.index = ++sensorIndex_;
  p.lastCommandIndex = filter_.last();
  p.packetLoss = stats_.packetLoss;
  p.enabled = state_ == BoardState::Enabled;
  p.timedOut = state_ == BoardState::TimedOut;
  p.sensors = simulation_.read();
  wire::SensorBytes bytes;
  wire::encode(p, bytes);
  if (delivered(rng_, stats_.droppedOut)) schedule(outbound_, now, bytes.data(), static_cast<long>(bytes.size()), peer_);
  takeDue(outbound_, now, [this](const Datagram& d) {
    if (socket_.sendTo(d.from, d.bytes.data(), static_cast<std::size_t>(d.size))) ++stats_.sensorsSent;
  });
}

}  // namespace sim
