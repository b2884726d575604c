// Learn scenarios are validated before anything runs, every problem naming its JSON path.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "learn_fixture.hpp"
#include "scenarios/learn/learn_scenario.hpp"

namespace mite::scenarios {
namespace {

std::vector<std::string> problems_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    load_learn_scenario_text(text, "test.json", sets, std::nullopt);
  } catch (const InputError& e) {
    return e.problems();
  }
  return {};
}

bool has_problem(const std::vector<std::string>& problems, const std::string& text) {
  return std::any_of(problems.begin(), problems.end(), [&](const std::string& p) { return p.find(text) != std::string::npos; });
}

TEST(LearnScenario, ShortScenarioLoadsWithItsSettings) {
  const LearnScenario s = load_learn_scenario_text(testing::short_learn_scenario(), "test.json", {}, std::nullopt);
  EXPECT_EQ(s.learn.iterations, 3);
  EXPECT_EQ(s.learn.random_trials, 4);
  EXPECT_EQ(s.learn.transitions_per_trial(), 10);
  EXPECT_EQ(s.learn.distill.horizon, 10);  // defaults to one trial
  EXPECT_EQ(s.learn.filter.subset_size, 40);
  EXPECT_EQ(s.learn.search_space.legs, 4);
  EXPECT_EQ(s.base.robots.front().name, "hamr");
  EXPECT_EQ(s.sha256.size(), 64u);
}

TEST(LearnScenario, NegativeTrialLengthIsRefusedWithItsPath) {
  const auto p = problems_of(testing::short_learn_scenario(), {"/learn/trial_s=-1"});
  EXPECT_TRUE(has_problem(p, "/learn/trial_s: expected a number in (0, 3600], got -1")) << ::testing::PrintToString(p);
}

TEST(LearnScenario, ZeroClustersAreRefused) {
  const auto p = problems_of(testing::short_learn_scenario(), {"/learn/filter/subset_size=0"});
  EXPECT_TRUE(has_problem(p, "/learn/filter/subset_size: expected an integer in [1, 1000000], got 0"))
      << ::testing::PrintToString(p);
}

TEST(LearnScenario, SubsetLargerThanTheDataIsRefused) {
  // 7 trials x 10 transitions = 70 collected.
  const auto p = problems_of(testing::short_learn_scenario(), {"/learn/filter/subset_size=71"});
  EXPECT_TRUE(has_problem(p, "/learn/filter/subset_size: expected at most the 70 transitions this run collects"))
      << ::testing::PrintToString(p);
  EXPECT_TRUE(problems_of(testing::short_learn_scenario(), {"/learn/filter/subset_size=70"}).empty());
}

TEST(LearnScenario, EveryProblemIsReportedAtOnce) {
  const auto p = problems_of(testing::short_learn_scenario(R"(, "bogus": 1)"),
                             {"/learn/iterations=0", "/learn/model/kind=tree", "/learn/control_interval_s=0.0007", "/robots/0/battery/capacity_j=-1"});
  EXPECT_TRUE(has_problem(p, "/learn/iterations: expected an integer in [1, 1000], got 0")) << ::testing::PrintToString(p);
  EXPECT_TRUE(has_problem(p, "/learn/bogus")) << ::testing::PrintToString(p);
  EXPECT_TRUE(has_problem(p, "/learn/model/kind")) << ::testing::PrintToString(p);
  EXPECT_TRUE(has_problem(p, "/learn/control_interval_s: expected a whole number")) << ::testing::PrintToString(p);
  EXPECT_TRUE(has_problem(p, "/robots/0/battery/capacity_j")) << ::testing::PrintToString(p);
}

TEST(LearnScenario, NeedsExactlyOneWalkerAndALearnObject) {
  std::string quad = testing::short_learn_scenario();
  quad.replace(quad.find("\"kind\": \"walker\""), 16, "\"kind\": \"quadrotor\"");
  EXPECT_TRUE(has_problem(problems_of(quad), "/robots/0/kind: a learn scenario's robot must be a walker"));
  std::string no_learn = testing::short_learn_scenario();
  no_learn = no_learn.substr(0, no_learn.find(",\n  \"learn\"")) + "}";
  EXPECT_TRUE(has_problem(problems_of(no_learn), "/learn: required")) << ::testing::PrintToString(problems_of(no_learn));
  EXPECT_TRUE(has_problem(problems_of(testing::short_learn_scenario(), {"/duration_s=3"}), "/duration_s: not used"));
}

TEST(LearnScenario, GaitHoldMustBeWholeIntervalsWithinATrial) {
  EXPECT_TRUE(has_problem(problems_of(testing::short_learn_scenario(), {"/learn/random_gait_hold_s=0.6"}),
                          "/learn/random_gait_hold_s: expected a whole number of control intervals"));
  EXPECT_TRUE(has_problem(problems_of(testing::short_learn_scenario(), {"/learn/random_gait_hold_s=0.07"}),
                          "/learn/random_gait_hold_s"));
  EXPECT_TRUE(problems_of(testing::short_learn_scenario(), {"/learn/random_gait_hold_s=0.1"}).empty());
}

TEST(LearnScenario, BadSearchSpaceIsRefusedWithItsPath) {
  const auto p = problems_of(testing::short_learn_scenario(), {"/learn/search_space/max_frequency_hz=2"});
  EXPECT_TRUE(has_problem(p, "/learn/search_space/max_frequency_hz")) << ::testing::PrintToString(p);
}

TEST(LearnScenario, DocsListEveryLearnKey) {
  std::set<std::string> patterns;
  load_learn_scenario_text(testing::short_learn_scenario(), "test.json", {}, std::nullopt, &patterns);
  std::ifstream in(std::string(MITE_SOURCE_DIR) + "/docs/LEARNING.md");
  const std::string docs((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(docs.empty());
  int learn_keys = 0;
  for (const auto& pattern : patterns) {
    if (pattern.rfind("/learn/", 0) != 0) continue;
    ++learn_keys;
    const std::string key = pattern.substr(std::string("/learn/").size());
    EXPECT_NE(docs.find("`" + key + "`"), std::string::npos) << key << " is not in docs/LEARNING.md";
  }
  EXPECT_GT(learn_keys, 30);
}

}  // namespace
}  // namespace mite::scenarios
