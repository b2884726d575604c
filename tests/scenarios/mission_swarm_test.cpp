// The swarm search (scenarios/examples/mission_swarm.json): two robots share what they find
// through the base station's shared channel. A card reaches the other robot only once the
// message is delivered (after the uplink and the broadcast), its bits are on the sender's bill,
// and without share_finds nothing is received.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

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
