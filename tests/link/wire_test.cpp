#include "robot/wire.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

using namespace robot;
using namespace robot::wire;

namespace {

CommandPacket someCommand() {
  CommandPacket p;
  p.session = 0x1234;
  p.index = 77;
  p.enable = true;
  p.timeoutMs = 50;
  for (int j = 0; j < 12; ++j) {
    p.command.q[j] = 0.1 * j - 0.5;
    p.command.v[j] = -0.25 * j;
    p.command.tau[j] = 0.125 * j - 1.0;
    p.command.kp[j] = 3.0;
    p.command.kd[j] = 0.3;
  }
  return p;
}

SensorPacket someSensors() {
  SensorPacket p;
  p.session = 0x1234;
  p.index = 1001;
  p.lastCommandIndex = 77;
  p.packetLoss = 3;
  p.enabled = true;
  p.sensors.time = 12.345;
  for (int j = 0; j < 12; ++j) p.sensors.q[j] = 0.5 - 0.05 * j, p.sensors.v[j] = 0.75 * j;
  p.sensors.imuOrientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vector3(1, 2, 3).normalized()));
  p.sensors.gyro = Vector3(0.1, -0.2, 0.3);
  p.sensors.accelerometer = Vector3(0.5, -0.25, 9.81);
  return p;
}

}  // namespace

TEST(Wire, PacketSizesAreThoseOfTheDocument) {
  // docs/wire-protocol.md: 262 and 172 bytes, the header 10, the CRC last
  EXPECT_EQ(kCommandBytes, 262u);
  EXPECT_EQ(kSensorBytes, 172u);
  CommandBytes b;
  CommandPacket p;
  p.command.kp[0] = 1.5;  // Kp of joint 0 at offset 162
  encode(p, b);
  float kp;
  std::memcpy(&kp, b.data() + 162, 4);
  EXPECT_EQ(kp, 1.5f);
}

TEST(Wire, Crc32IsTheIeeeOne) {
  const std::string check = "123456789";  // the standard check value
  EXPECT_EQ(crc32(reinterpret_cast<const std::uint8_t*>(check.data()), check.size()), 0xCBF43926u);
}

TEST(Wire, PacketsRoundTripToFloatPrecision) {
  CommandBytes cb;
  const CommandPacket c = someCommand();
  encode(c, cb);
  CommandPacket c2;
  std::string why;
  ASSERT_TRUE(decode(cb.data(), cb.size(), c2, &why)) << why;
  EXPECT_EQ(c2.session, c.session);
  EXPECT_EQ(c2.index, c.index);
  EXPECT_EQ(c2.enable, c.enable);
  EXPECT_EQ(c2.timeoutMs, c.timeoutMs);
  EXPECT_LT((c2.command.q - c.command.q).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((c2.command.tau - c.command.tau).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((c2.command.kd - c.command.kd).cwiseAbs().maxCoeff(), 1e-7);
  SensorBytes sb;
  const SensorPacket s = someSensors();
  encode(s, sb);
  SensorPacket s2;
  ASSERT_TRUE(decode(sb.data(), sb.size(), s2, &why)) << why;
  EXPECT_EQ(s2.index, s.index);
  EXPECT_EQ(s2.lastCommandIndex, s.lastCommandIndex);
  EXPECT_EQ(s2.packetLoss, s.packetLoss);
  EXPECT_EQ(s2.sensors.time, s.sensors.time);  // 64-bit: exact
  EXPECT_LT((s2.sensors.q - s.sensors.q).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT(s2.sensors.imuOrientation.angularDistance(s.sensors.imuOrientation), 1e-6);
  EXPECT_LT((s2.sensors.accelerometer - s.sensors.accelerometer).norm(), 1e-5);
}

TEST(Wire, EveryCorruptedByteIsRefusedNamingWhy) {
  CommandBytes good;
  encode(someCommand(), good);
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (std::uint8_t flip : {0x01, 0x80}) {
      CommandBytes bad = good;
      bad[i] ^= flip;
      CommandPacket out;
      std::string why;
      EXPECT_FALSE(decode(bad.data(), bad.size(), out, &why)) << "byte " << i;
      EXPECT_FALSE(why.empty());
    }
  }
  CommandPacket out;
  std::string why;
  Refusal kind = Refusal::Stale;
  EXPECT_FALSE(decode(good.data(), good.size() - 1, out, &why, &kind));
  EXPECT_NE(why.find("size"), std::string::npos) << why;
  EXPECT_EQ(kind, Refusal::Size);
  CommandBytes flipped = good;
  flipped[100] ^= 0x04;
  EXPECT_FALSE(decode(flipped.data(), flipped.size(), out, nullptr, &kind));
  EXPECT_EQ(kind, Refusal::Checksum);
  SensorBytes sensor;
  encode(someSensors(), sensor);
  EXPECT_FALSE(decode(sensor.data(), sensor.size(), out, &why));  // a sensor packet is no command
  EXPECT_NE(why.find("size"), std::string::npos) << why;
}

TEST(Wire, AnotherVersionAndNonFiniteOrNegativeGainsAreRefused) {
  CommandBytes b;
  encode(someCommand(), b);
  b[4] = 9;  // version 9, re-sealed: a well-formed packet of another protocol
  const std::uint32_t crc = crc32(b.data(), b.size() - kCrcBytes);
  for (int i = 0; i < 4; ++i) b[b.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  CommandPacket out;
  std::string why;
  Refusal kind = Refusal::Size;
  EXPECT_FALSE(decode(b.data(), b.size(), out, &why, &kind));
  EXPECT_NE(why.find("protocol version 9"), std::string::npos) << why;
  EXPECT_EQ(kind, Refusal::Version);
  CommandPacket nan = someCommand();
  nan.command.tau[4] = std::nan("");
  encode(nan, b);
  EXPECT_FALSE(decode(b.data(), b.size(), out, &why));
  EXPECT_EQ(why, "tau[4] is not finite");
  CommandPacket negative = someCommand();
  negative.command.kp[11] = -1.0;
  encode(negative, b);
  EXPECT_FALSE(decode(b.data(), b.size(), out, &why, &kind));
  EXPECT_EQ(why, "kp[11] is negative");
  EXPECT_EQ(kind, Refusal::Value);
  EXPECT_FALSE(decode(b.data(), b.size(), out, nullptr, &kind));  // the kind without the words
  EXPECT_EQ(kind, Refusal::Value);
}

TEST(Wire, StaleReplayedAndForeignPacketsAreRefusedAndCounted) {
  SequenceFilter f;
  EXPECT_TRUE(f.accept(7, 100));
  EXPECT_TRUE(f.accept(7, 101));
  EXPECT_FALSE(f.accept(7, 101));  // replayed
  EXPECT_FALSE(f.accept(7, 50));   // stale
  EXPECT_TRUE(f.accept(7, 105));   // a gap (lost packets) is fine
  EXPECT_FALSE(f.accept(8, 106));  // another session
  EXPECT_EQ(f.refused(), 3u);
  SequenceFilter wrap;  // the index wraps around 2³²
  EXPECT_TRUE(wrap.accept(1, 0xFFFFFFFEu));
  EXPECT_TRUE(wrap.accept(1, 1u));
  EXPECT_FALSE(wrap.accept(1, 0xFFFFFFFFu));
}

TEST(Wire, RandomBytesNeverDecode) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> byte(0, 255), size(0, 400);
  int accepted = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::vector<std::uint8_t> b(static_cast<std::size_t>(trial % 3 == 0 ? kCommandBytes : size(rng)));
    for (auto& x : b) x = static_cast<std::uint8_t>(byte(rng));
    if (trial % 2 == 0 && b.size() >= kHeaderBytes) {  // a valid header, random rest: the checksum must catch it
      CommandBytes good;
      encode(someCommand(), good);
      std::copy(good.begin(), good.begin() + kHeaderBytes, b.begin());
    }
    CommandPacket c;
    SensorPacket s;
    accepted += decode(b.data(), b.size(), c) + decode(b.data(), b.size(), s);
  }
  EXPECT_EQ(accepted, 0);
}
