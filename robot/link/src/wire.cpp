#include "robot/wire.hpp"

#include <cmath>
#include <cstring>

namespace robot::wire {

std::uint32_t crc32(const std::uint8_t* data, std::size_t n) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) c = table[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

namespace {

/// Little-endian writer and reader over a fixed buffer (the layout is the order of the calls).
struct Writer {
  std::uint8_t* p;
  template <class T>
  void put(T value) {
    for (std::size_t i = 0; i < sizeof(T); ++i) *p++ = static_cast<std::uint8_t>(value >> (8 * i));
  }
  void real(float x) {
    std::uint32_t u;
    std::memcpy(&u, &x, 4);
    put(u);
  }
  void real64(double x) {
    std::uint64_t u;
    std::memcpy(&u, &x, 8);
    put(u);
  }
  void joints(const JointVector& j) {
    for (int i = 0; i < 12; ++i) real(static_cast<float>(j[i]));
  }
};

struct Reader {
  const std::uint8_t* p;
  template <class T>
  T get() {
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<T>(static_cast<T>(*p++) << (8 * i));
    return v;
  }
  float real() {
    const std::uint32_t u = get<std::uint32_t>();
    float x;
    std::memcpy(&x, &u, 4);
    return x;
  }
  double real64() {
    const std::uint64_t u = get<std::uint64_t>();
    double x;
    std::memcpy(&x, &u, 8);
    return x;
  }
  void joints(JointVector& j) {
    for (int i = 0; i < 12; ++i) j[i] = real();
  }
};

void header(Writer& w, PacketType type, std::size_t total) {
  w.put<std::uint32_t>(kMagic);
  w.put<std::uint16_t>(kVersion);
  w.put<std::uint8_t>(static_cast<std::uint8_t>(type));
  w.put<std::uint8_t>(0);
  w.put<std::uint16_t>(static_cast<std::uint16_t>(total - kHeaderBytes - kCrcBytes));
}

void seal(std::uint8_t* begin, std::size_t total) {
  Writer w{begin + total - kCrcBytes};
  w.put<std::uint32_t>(crc32(begin, total - kCrcBytes));
}

/// A refusal: its kind, and its reason in words only if asked (`reason` builds it).
template <class Reason>
bool fail(std::string* why, Refusal* kind, Refusal k, Reason&& reason) {
  if (kind) *kind = k;
  if (why) *why = reason();
  return false;
}

/// The checks every packet passes before its payload is read.
bool check(const std::uint8_t* data, std::size_t n, PacketType type, std::size_t expected, std::string* why, Refusal* kind) {
  if (n != expected) {
    return fail(why, kind, Refusal::Size,
                [&] { return "size " + std::to_string(n) + " bytes, expected " + std::to_string(expected); });
  }
  Reader r{data};
  if (r.get<std::uint32_t>() != kMagic) return fail(why, kind, Refusal::Magic, [] { return std::string("not a Solo-12 packet (magic)"); });
  const std::uint16_t version = r.get<std::uint16_t>();
  if (version != kVersion) {
    return fail(why, kind, Refusal::Version, [&] {
      return "protocol version " + std::to_string(version) + ", this side speaks " + std::to_string(kVersion);
    });
  }
  const std::uint8_t t = r.get<std::uint8_t>();
  if (t != static_cast<std::uint8_t>(type)) {
    return fail(why, kind, Refusal::Type, [&] {
      return "packet type " + std::to_string(t) + " where " + std::to_string(static_cast<int>(type)) + " was expected";
    });
  }
  r.get<std::uint8_t>();
  if (r.get<std::uint16_t>() != expected - kHeaderBytes - kCrcBytes) {
    return fail(why, kind, Refusal::Length, [] { return std::string("payload length"); });
  }
  Reader c{data + n - kCrcBytes};
  if (c.get<std::uint32_t>() != crc32(data, n - kCrcBytes)) {
    return fail(why, kind, Refusal::Checksum, [] { return std::string("checksum (CRC-32) mismatch"); });
  }
  return true;
}

}  // namespace

void encode(const CommandPacket& p, CommandBytes& out) {
  Writer w{out.data()};
  header(w, PacketType::Command, out.size());
  w.put<std::uint16_t>(p.session);
  w.put<std::uint32_t>(p.index);
  w.put<std::uint8_t>(p.enable ? 1 : 0);
  w.put<std::uint8_t>(p.timeoutMs);
  for (const JointVector* j : {&p.command.q, &p.command.v, &p.command.tau, &p.command.kp, &p.command.kd}) w.joints(*j);
  seal(out.data(), out.size());
}

void encode(const SensorPacket& p, SensorBytes& out) {
  Writer w{out.data()};
  header(w, PacketType::Sensor, out.size());
  w.put<std::uint16_t>(p.session);
  w.put<std::uint32_t>(p.index);
  w.put<std::uint32_t>(p.lastCommandIndex);
  w.put<std::uint16_t>(p.packetLoss);
  w.put<std::uint8_t>(p.enabled ? 1 : 0);
  w.put<std::uint8_t>(p.timedOut ? 1 : 0);
  w.real64(p.sensors.time);
  w.joints(p.sensors.q);
  w.joints(p.sensors.v);
  const Eigen::Quaterniond& o = p.sensors.imuOrientation;
  for (double x : {o.w(), o.x(), o.y(), o.z()}) w.real(static_cast<float>(x));
  for (int i = 0; i < 3; ++i) w.real(static_cast<float>(p.sensors.gyro[i]));
  for (int i = 0; i < 3; ++i) w.real(static_cast<float>(p.sensors.accelerometer[i]));
  seal(out.data(), out.size());
}

bool decode(const std::uint8_t* data, std::size_t n, CommandPacket& out, std::string* why, Refusal* kind) {
  if (!check(data, n, PacketType::Command, kCommandBytes, why, kind)) return false;
  Reader r{data + kHeaderBytes};
  CommandPacket p;
  p.session = r.get<std::uint16_t>();
  p.index = r.get<std::uint32_t>();
  const std::uint8_t enable = r.get<std::uint8_t>();
  if (enable > 1) return fail(why, kind, Refusal::Value, [&] { return "enable flag " + std::to_string(enable); });
  p.enable = enable == 1;
  p.timeoutMs = r.get<std::uint8_t>();
  const char* names[5] = {"q", "v", "tau", "kp", "kd"};
  JointVector* fields[5] = {&p.command.q, &p.command.v, &p.command.tau, &p.command.kp, &p.command.kd};
  for (int f = 0; f < 5; ++f) {
    r.joints(*fields[f]);
    for (int j = 0; j < 12; ++j) {
      const double x = (*fields[f])[j];
      const auto field = [&] { return std::string(names[f]) + "[" + std::to_string(j) + "]"; };
      if (!std::isfinite(x)) return fail(why, kind, Refusal::Value, [&] { return field() + " is not finite"; });
      if (f >= 3 && x < 0.0) return fail(why, kind, Refusal::Value, [&] { return field() + " is negative"; });
    }
  }
  out = p;
  return true;
}

bool decode(const std::uint8_t* data, std::size_t n, SensorPacket& out, std::string* why, Refusal* kind) {
  if (!check(data, n, PacketType::Sensor, kSensorBytes, why, kind)) return false;
  Reader r{data + kHeaderBytes};
  SensorPacket p;
  p.session = r.get<std::uint16_t>();
  p.index = r.get<std::uint32_t>();
  p.lastCommandIndex = r.get<std::uint32_t>();
  p.packetLoss = r.get<std::uint16_t>();
  const std::uint8_t enabled = r.get<std::uint8_t>(), timedOut = r.get<std::uint8_t>();
  if (enabled > 1 || timedOut > 1) return fail(why, kind, Refusal::Value, [] { return std::string("status flags"); });
  p.enabled = enabled == 1, p.timedOut = timedOut == 1;
  p.sensors.time = r.real64();
  r.joints(p.sensors.q);
  r.joints(p.sensors.v);
  double o[4];
  for (double& x : o) x = r.real();
  p.sensors.imuOrientation = Eigen::Quaterniond(o[0], o[1], o[2], o[3]);
  for (int i = 0; i < 3; ++i) p.sensors.gyro[i] = r.real();
  for (int i = 0; i < 3; ++i) p.sensors.accelerometer[i] = r.real();
  if (!std::isfinite(p.sensors.time) || !p.sensors.q.allFinite() || !p.sensors.v.allFinite() ||
      !p.sensors.imuOrientation.coeffs().allFinite() || !p.sensors.gyro.allFinite() || !p.sensors.accelerometer.allFinite()) {
    return fail(why, kind, Refusal::Value, [] { return std::string("a non-finite sensor value"); });
  }
  out = p;
  return true;
}

long RefusalCounts::total() const {
  long n = 0;
  for (long c : count) n += c;
  return n;
}

std::string RefusalCounts::json() const {
  std::string s = "{";
  for (std::size_t i = 0; i < kKinds.size(); ++i) {
    s += (i ? ", \"" : "\"") + std::string(kKinds[i]) + "\": " + std::to_string(count[i]);
  }
  return s + "}";
}

bool SequenceFilter::accept(std::uint16_t session, std::uint32_t index) {
  if (started_ && (session != session_ || static_cast<std::int32_t>(index - last_) <= 0)) {
    ++refused_;
    return false;
  }
  started_ = true;
  session_ = session;
  last_ = index;
  return true;
}

}  // namespace robot::wire
