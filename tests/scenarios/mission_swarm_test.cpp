// The swarm search (scenarios/examples/mission_swarm.json): two robots share what they find
// through the base station's shared channel. A card reaches the other robot only once the
// message is delivered (after the uplink and the broadcast), its bits are on the sender's bill
// and its reception on the receiver's, and without share_finds nothing is received.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "energy/placement.hpp"
#include "robots/radio.hpp"
#include "scenarios/tasks/task.hpp"
#include "tests/support/process.hpp"

using mite::testing::read_text_file;
using mite::testing::run_process;
using nlohmann::json;

namespace {

json run_swarm(const std::vector<std::string>& sets) {
  const std::string out = mite::testing::make_temp_dir("mission_swarm") + "/out";
  std::vector<std::string> args = {MITE_BINARY, "run", std::string(MITE_SOURCE_DIR) + "/scenarios/examples/mission_swarm.json", "--out", out,
                                   "--quiet", "--set", "/duration_s=40"};
  for (const std::string& s : sets) args.insert(args.end(), {"--set", s});
  const auto r = run_process(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return {};
  const json report = json::parse(read_text_file(out + "/report.json"));
  std::filesystem::remove_all(out);
  return report;
}

double component_j(const json& robot, const std::string& name) {
  double j = 0;
  for (const auto& c : robot["energy"]["components"])
    if (c["component"] == name) j += c["joules"].get<double>();
  return j;
}

std::int64_t component_count(const json& robot, const std::string& name) {
  std::int64_t n = 0;
  for (const auto& c : robot["energy"]["components"])
    if (c["component"] == name) n += c["count"].get<std::int64_t>();
  return n;
}

}  // namespace

TEST(MissionSwarm, AFindReachesTheOtherRobotOnlyWhenItsMessageIsDelivered) {
  const json report = run_swarm({});
  ASSERT_EQ(report["robots"].size(), 2u);
  int received = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    const json& robot = report["robots"][i];
    const json& other = report["robots"][1 - i];
    for (const auto& card : robot["mission"][0]["cards_received"]) {
      ++received;
      EXPECT_EQ(card["from"], other["name"]);
      // Up and down at 1 Mbit/s: at least 2 x 176 bits of air time after the find.
      EXPECT_GE(card["received_at_s"].get<double>() - card["found_at_s"].get<double>(), 2 * 176 / 1e6) << card.dump();
      bool sent = false;
      for (const auto& find : other["mission"][0]["finds"]) sent |= find["class"] == card["class"];
      EXPECT_TRUE(sent) << card.dump();
      EXPECT_GT(component_j(other, "tx"), 0.0);
    }
  }
  EXPECT_GE(received, 1);
  const json alone = run_swarm({"/robots/0/tasks/2/swarm/share_finds=false", "/robots/1/tasks/2/swarm/share_finds=false"});
  for (const auto& robot : alone["robots"]) {
    EXPECT_TRUE(robot["mission"][0]["cards_received"].empty());
    EXPECT_EQ(component_j(robot, "tx"), 0.0);
  }
}

// scout_1 shares nothing, so every bit its radio receives is scout_0's cards coming down: the
// broadcast's frame bits per card received, priced at its rx price, on its own bill.
TEST(MissionSwarm, TheReceiverPaysForReceivingEachCard) {
  const json report = run_swarm({"/robots/1/tasks/2/swarm/share_finds=false", "/duration_s=90"});
  ASSERT_EQ(report["robots"].size(), 2u);
  const json& sender = report["robots"][0];
  const json& receiver = report["robots"][1];
  const std::int64_t per_card = mite::energy::frame_bits(mite::scenarios::kSharedCardBits, mite::robots::RadioParams{});
  const auto received = static_cast<std::int64_t>(receiver["mission"][0]["cards_received"].size());
  ASSERT_GE(received, 1) << "the premise: scout_0 finds a card and shares it";
  EXPECT_EQ(component_count(receiver, "rx"), received * per_card);
  EXPECT_NEAR(component_j(receiver, "rx"), static_cast<double>(received * per_card) * 1e-9, 1e-15) << "1 nJ per bit received";
  EXPECT_EQ(component_j(receiver, "tx"), 0.0) << "it sent nothing";
  // The sender's bill is what it was: its uplink and its own copy of the broadcast per card.
  const auto sent = static_cast<std::int64_t>(sender["mission"][0]["finds"].size());
  EXPECT_EQ(component_count(sender, "rx"), sent * per_card);
  EXPECT_TRUE(sender["mission"][0]["cards_received"].empty());
}

// A teammate's find is trusted (the search for its class stops) but scored apart from the
// robot's own: each card received says whether it was true.
TEST(MissionSwarm, ReceivedCardsAreScoredApartFromTheRobotsOwnFinds) {
  const json report = run_swarm({"/robots/1/tasks/2/swarm/share_finds=false", "/duration_s=90"});
  ASSERT_EQ(report["robots"].size(), 2u);
  const json& mission = report["robots"][1]["mission"][0];
  ASSERT_FALSE(mission["cards_received"].empty());
  std::int64_t false_reports = 0;
  for (const auto& card : mission["cards_received"]) {
    ASSERT_TRUE(card.contains("correct")) << card.dump();
    ASSERT_TRUE(card.contains("position_m")) << card.dump();
    false_reports += card["target"].get<bool>() && !card["correct"].get<bool>();
  }
  EXPECT_EQ(mission["false_reports_received"], false_reports);
  for (const auto& target : mission["targets"]) {
    bool reported = false;
    for (const auto& card : mission["cards_received"]) reported |= card["class"] == target["class"];
    EXPECT_EQ(!target["reported"].is_null(), reported) << target.dump();
  }
}
