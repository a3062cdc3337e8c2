#pragma once
// The wire protocol between the controller and a Solo-12 board (or its emulator), modelled on the ODRI
// master board's packets: one command packet and one sensor packet per millisecond, a session id, running
// indices, the board's command timeout. Ours adds a version, a type, a length and a CRC-32 to every
// packet, and sends IEEE-754 values instead of the board's fixed-point ones. Field by field:
// docs/wire-protocol.md. Little-endian on the wire.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "robot/interface.hpp"

namespace robot::wire {

inline constexpr std::uint32_t kMagic = 0x50323153;  ///< "S12P"
inline constexpr std::uint16_t kVersion = 1;
inline constexpr std::size_t kHeaderBytes = 4 + 2 + 1 + 1 + 2;  ///< magic, version, type, reserved, payload length
inline constexpr std::size_t kCrcBytes = 4;

enum class PacketType : std::uint8_t { Command = 1, Sensor = 2 };

/// Controller → board, every control tick.
struct CommandPacket {
  std::uint16_t session = 0;       ///< chosen by the controller at start; the board answers only to it
  std::uint32_t index = 0;         ///< +1 per packet; the board refuses one not newer than the last
  bool enable = false;             ///< motors powered (false: the board damps)
  std::uint8_t timeoutMs = 0;      ///< the board damps after this long without a valid command (0: never)
  JointCommand command;            ///< q*, v*, τ_ff, Kp, Kd per joint (rad, rad/s, N·m, N·m/rad, N·m·s/rad)
};

/// Board → controller, every control tick.
struct SensorPacket {
  std::uint16_t session = 0;
  std::uint32_t index = 0;            ///< +1 per packet
  std::uint32_t lastCommandIndex = 0; ///< the newest command the board applied
  std::uint16_t packetLoss = 0;       ///< commands the board found missing (wraps)
  bool enabled = false;               ///< motors powered
  bool timedOut = false;              ///< damping because no valid command arrived within the timeout
  SensorData sensors;                 ///< joints, IMU (orientation, gyroscope, specific force), time
};

inline constexpr std::size_t kCommandBytes = kHeaderBytes + 2 + 4 + 1 + 1 + 5 * 12 * 4 + kCrcBytes;
inline constexpr std::size_t kSensorBytes = kHeaderBytes + 2 + 4 + 4 + 2 + 1 + 1 + 8 + 2 * 12 * 4 + 4 * 4 + 6 * 4 + kCrcBytes;
using CommandBytes = std::array<std::uint8_t, kCommandBytes>;
using SensorBytes = std::array<std::uint8_t, kSensorBytes>;

/// CRC-32 (IEEE 802.3, reflected, the zlib/Ethernet one) of n bytes.
std::uint32_t crc32(const std::uint8_t* data, std::size_t n);

void encode(const CommandPacket& p, CommandBytes& out);
void encode(const SensorPacket& p, SensorBytes& out);

/// Why a packet was refused: the decoder's checks (Value: a flag, a non-finite value or a negative
/// gain), then the sequence's (Session: another session's; Stale: not newer than the last accepted —
/// late, reordered or replayed).
enum class Refusal : std::uint8_t { Size, Magic, Version, Type, Length, Checksum, Value, Session, Stale };

/// Decodes a received datagram; false if it must not be applied, with its kind in *kind and, if `why` is
/// given, the check that failed in words (the field and joint of a bad value). Never reads past n, and
/// builds no text unless asked.
bool decode(const std::uint8_t* data, std::size_t n, CommandPacket& out, std::string* why = nullptr, Refusal* kind = nullptr);
bool decode(const std::uint8_t* data, std::size_t n, SensorPacket& out, std::string* why = nullptr, Refusal* kind = nullptr);

/// Packets one end refused, by kind.
struct RefusalCounts {
  static constexpr std::array<const char*, 9> kKinds = {"size",     "magic", "version", "type", "length",
                                                        "checksum", "value", "session", "stale"};
  std::array<long, 9> count{};
  void add(Refusal kind) { ++count[static_cast<std::size_t>(kind)]; }
  long of(Refusal kind) const { return count[static_cast<std::size_t>(kind)]; }
  long total() const;
  /// {"size": 0, ...} for the run summaries.
  std::string json() const;
};

/// Refuses stale and replayed packets: accepts an index only if newer than the last accepted one
/// (modulo 2³², within half the range), and only of its session. Counts what it refused.
class SequenceFilter {
 public:
  bool accept(std::uint16_t session, std::uint32_t index);
  void reset() { started_ = false; }
  std::uint32_t refused() const { return refused_; }
  std::uint32_t last() const { return last_; }

 private:
  bool started_ = false;
  std::uint16_t session_ = 0;
  std::uint32_t last_ = 0, refused_ = 0;
};

}  // namespace robot::wire
