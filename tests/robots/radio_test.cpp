#include "robots/radio.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace mite::robots {
namespace {

bool same(const Transmission& a, const Transmission& b) {
  return a.packets == b.packets && a.packets_delivered == b.packets_delivered && a.attempts == b.attempts &&
         a.lost == b.lost && a.retries == b.retries && a.bits_sent == b.bits_sent && a.delivered == b.delivered &&
         a.airtime == b.airtime && a.duration == b.duration;
}

TEST(Radio, LosslessFrameIsThePapersBitsAndAirtime) {
  RadioParams radio;  // 1 Mbit/s, no header bits
  sim::RandomStream loss(1, "robot/0/radio");
  const Transmission t = transmit(radio, 128 * 128 * 8, loss);
  EXPECT_EQ(t.packets, 130);  // ceil(131072 / 1016)
  EXPECT_EQ(t.attempts, 130);
  EXPECT_EQ(t.lost, 0);
  EXPECT_EQ(t.bits_sent, 131072);
  EXPECT_TRUE(t.delivered);
  EXPECT_EQ(t.airtime, 131'072'000);  // 131.072 ms; energy/'s x10 overhead makes it 1.31072 s
}

TEST(Radio, HeadersAndLatencyAddUp) {
  RadioParams radio;
  radio.header_bits_per_packet = 48;
  radio.payload_bits_per_packet = 1000;
  radio.latency = 2 * sim::kMillisecond;
  radio.bitrate_bps = 250'000;
  sim::RandomStream loss(1, "radio");
  const Transmission t = transmit(radio, 2500, loss);
  EXPECT_EQ(t.packets, 3);
  EXPECT_EQ(t.bits_sent, 2500 + 3 * 48);
  EXPECT_EQ(t.airtime, 10'576'000);  // 2644 bits / 250 kbit/s
  EXPECT_EQ(t.duration, t.airtime + 2 * sim::kMillisecond);
  const Transmission empty = transmit(radio, 0, loss);
  EXPECT_EQ(empty.packets, 0);
  EXPECT_TRUE(empty.delivered);
  EXPECT_EQ(empty.duration, 2 * sim::kMillisecond);
}

TEST(Radio, LossIsReproducibleBySeed) {
  RadioParams radio;
  radio.loss_probability = 0.3;
  sim::RandomStream a(42, "robot/0/radio"), b(42, "robot/0/radio"), c(43, "robot/0/radio");
  bool any_difference = false;
  for (int message = 0; message < 20; ++message) {
    const Transmission ta = transmit(radio, 50'000, a), tb = transmit(radio, 50'000, b), tc = transmit(radio, 50'000, c);
    EXPECT_TRUE(same(ta, tb)) << "message " << message;
    any_difference = any_difference || !same(ta, tc);
  }
  EXPECT_TRUE(any_difference);
}

TEST(Radio, RetriesRecoverLossesAtTheExpectedRate) {
  RadioParams radio;
  radio.loss_probability = 0.2;
  radio.max_retries = 50;  // never gives up in practice
  sim::RandomStream loss(9, "radio");
  const Transmission t = transmit(radio, 1016 * 20000, loss);
  EXPECT_TRUE(t.delivered);
  EXPECT_EQ(t.packets_delivered, 20000);
  EXPECT_EQ(t.attempts, t.packets + t.retries);
  EXPECT_EQ(t.lost, t.retries);  // every loss was retried
  // Attempts per packet are geometric with mean 1 / (1 - p) = 1.25.
  EXPECT_NEAR(static_cast<double>(t.attempts) / t.packets, 1.25, 0.01);
  EXPECT_EQ(t.bits_sent, t.attempts * 1016);
}

TEST(Radio, APacketOutOfRetriesEndsTheMessage) {
  RadioParams radio;
  radio.loss_probability = 0.9;
  radio.max_retries = 0;
  sim::RandomStream loss(3, "radio");
  const Transmission t = transmit(radio, 1016 * 100, loss);
  EXPECT_FALSE(t.delivered);
  EXPECT_LT(t.packets_delivered, t.packets);
  EXPECT_EQ(t.attempts, t.packets_delivered + 1);  // the failed packet was the last one sent
  EXPECT_EQ(t.lost, 1);
}

TEST(Radio, AirtimeRoundsUpToANanosecond) {
  RadioParams r;
  r.bitrate_bps = 3.0;
  sim::RandomStream loss(1, "radio");
  EXPECT_EQ(transmit(r, 1, loss).airtime, 333'333'334);
  EXPECT_EQ(transmit(r, 3, loss).airtime, 1'000'000'000);
  EXPECT_EQ(transmit(r, 0, loss).airtime, 0);
  r.bitrate_bps = 1.5e9;
  EXPECT_EQ(transmit(r, 1, loss).airtime, 1);
}

TEST(Radio, ValidationNamesTheField) {
  RadioParams r;
  r.loss_probability = 1.0;
  r.payload_bits_per_packet = 0;
  r.latency = -1;
  const sim::Problems p = r.validate();
  EXPECT_THAT(p, ::testing::Contains(::testing::HasSubstr("loss_probability: expected a number in [0, 1), got 1")));
  EXPECT_THAT(p, ::testing::Contains(::testing::HasSubstr("payload_bits_per_packet: expected an integer in [1, ")));
  EXPECT_THAT(p, ::testing::Contains(::testing::HasSubstr("latency: expected a time >= 0")));
  EXPECT_TRUE(RadioParams{}.validate().empty());
}

}  // namespace
}  // namespace mite::robots
