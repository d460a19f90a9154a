#include "pushgrasp/eval/plan.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

namespace pushgrasp::eval {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

bool Has(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

TEST(PlanTest, E1HasBothVariantsOnTheSameSeeds) {
  PlanParams p;
  p.experiments = {"e1"};
  p.trials = 3;
  p.first_seed = 7;
  const Plan plan = MakePlan(p);
  EXPECT_FALSE(plan.bench);
  ASSERT_EQ(plan.trials.size(), 6u);
  EXPECT_EQ(plan.trials[0].id, "e1-push-s007");
  EXPECT_EQ(plan.trials[2].seed, 9u);
  EXPECT_EQ(plan.trials[3].id, "e1-no_push-s007");
  for (const Trial& t : plan.trials) {
    EXPECT_EQ(t.scenario, "pile");
    EXPECT_EQ(Has(t.run_args, "--no-push"), t.variant == "no_push") << t.id;
    EXPECT_TRUE(t.config_yaml.empty());
  }
}

TEST(PlanTest, AllHasEveryExperimentOnceAndTheBench) {
  PlanParams p;
  p.experiments = {"all", "e1"};
  p.trials = 2;
  const Plan plan = MakePlan(p);
  EXPECT_TRUE(plan.bench);
  std::set<std::string> ids, variants;
  for (const Trial& t : plan.trials) {
    EXPECT_TRUE(ids.insert(t.id).second) << "duplicate " << t.id;
    variants.insert(t.experiment + "/" + t.variant);
  }
  EXPECT_EQ(plan.trials.size(), 2u * 11);
  EXPECT_EQ(variants.size(), 11u);
  for (const Trial& t : plan.trials) {
    if (t.experiment == "e2") {
      EXPECT_EQ(t.scenario, "boulder_" + t.variant);
    }
    if (t.experiment == "ablations") {
      EXPECT_FALSE(t.config_yaml.empty()) << t.id;
    }
  }
}

TEST(PlanTest, FaultsRunEveryClassAgainstTheSameSeedsWithoutFaults) {
  PlanParams p;
  p.experiments = {"faults"};
  p.trials = 2;
  p.first_seed = 1001;
  const Plan plan = MakePlan(p);
  EXPECT_FALSE(plan.bench);
  ASSERT_EQ(plan.trials.size(), 2u * 8);
  EXPECT_EQ(plan.trials[0].id, "faults-none-s1001");
  EXPECT_EQ(plan.trials[1].id, "faults-none-s1002");
  std::set<std::string> classes;
  for (const Trial& t : plan.trials) {
    EXPECT_EQ(t.scenario, "pile");
    EXPECT_TRUE(t.seed == 1001 || t.seed == 1002) << t.id;
    const auto f = std::find(t.run_args.begin(), t.run_args.end(), "--faults");
    if (t.variant == "none") {
      EXPECT_EQ(f, t.run_args.end()) << t.id;
    } else {
      ASSERT_NE(f, t.run_args.end()) << t.id;
      EXPECT_EQ(*(f + 1), t.variant);
    }
    classes.insert(t.variant);
    EXPECT_EQ(ParseTrialId(t.id).variant, t.variant);
  }
  EXPECT_EQ(classes, (std::set<std::string>{"none", "depth_dropout", "ft", "odometry", "slip",
                                            "servo_timeout", "base_short", "all"}));
  // "all" is the paper's experiments: the faults are asked for by name.
  p.experiments = {"all"};
  for (const Trial& t : MakePlan(p).trials) EXPECT_NE(t.experiment, "faults") << t.id;
}

TEST(PlanTest, FieldRunsTheFieldScenarioAndIsNotPartOfAll) {
  PlanParams p;
  p.experiments = {"field"};
  p.trials = 3;
  p.first_seed = 1001;
  const Plan plan = MakePlan(p);
  ASSERT_EQ(plan.trials.size(), 3u);
  EXPECT_EQ(plan.trials[0].id, "field-push-s1001");
  for (const Trial& t : plan.trials) {
    EXPECT_EQ(t.scenario, "field");
    EXPECT_TRUE(t.config_yaml.empty());
  }
  p.experiments = {"all"};
  for (const Trial& t : MakePlan(p).trials) EXPECT_NE(t.experiment, "field") << t.id;
}

TEST(PlanTest, AblationsBringTheFullSystem) {
  PlanParams p;
  p.experiments = {"ablations"};
  p.trials = 1;
  p.max_actions = 3;
  const Plan plan = MakePlan(p);
  ASSERT_EQ(plan.trials.size(), 7u);
  EXPECT_EQ(plan.trials[0].id, "e1-push-s001");
  EXPECT_EQ(plan.trials[1].id, "ablations-no_trim-s001");
  EXPECT_THAT(plan.trials[1].config_yaml, HasSubstr("trim_fraction: 0"));
  EXPECT_THAT(plan.trials[2].config_yaml, HasSubstr("kappa: 1"));
  EXPECT_THAT(plan.trials[3].config_yaml, HasSubstr("failure_memory: false"));
  EXPECT_THAT(plan.trials[4].config_yaml, HasSubstr("border_push: false"));
  EXPECT_THAT(plan.trials[5].config_yaml, HasSubstr("enabled: false"));
  EXPECT_THAT(plan.trials[6].config_yaml, HasSubstr("close_toward_centre: false"));
  EXPECT_TRUE(Has(plan.trials[0].run_args, "--max-actions"));
}

TEST(PlanTest, BadParamsNameTheOption) {
  PlanParams p;
  p.experiments = {"e4"};
  EXPECT_THROW(MakePlan(p), std::invalid_argument);
  try {
    MakePlan(p);
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("--experiment: unknown experiment 'e4'"));
  }
  p.experiments = {};
  EXPECT_THROW(MakePlan(p), std::invalid_argument);
  p.experiments = {"e1"};
  p.trials = 0;
  try {
    MakePlan(p);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("--trials"));
  }
  p.trials = 1;
  p.camera = "X";
  EXPECT_THROW(MakePlan(p), std::invalid_argument);
}

TEST(PlanTest, NamedSeedSetsAndRanges) {
  const SeedSet tuning = ResolveSeedSet("tuning");
  EXPECT_EQ(tuning.first, 1u);
  EXPECT_EQ(tuning.count, 20);
  const SeedSet validation = ResolveSeedSet("validation");
  EXPECT_EQ(validation.first, 1001u);
  EXPECT_EQ(validation.count, 20);
  const SeedSet range = ResolveSeedSet("7-9");
  EXPECT_EQ(range.name, "7-9");
  EXPECT_EQ(range.first, 7u);
  EXPECT_EQ(range.count, 3);
  EXPECT_EQ(ResolveSeedSet("5-5").count, 1);
  for (const char* bad : {"", "tune", "5", "-5", "5-", "a-b", "9-3", "1-100000000", "1--2"}) {
    try {
      ResolveSeedSet(bad);
      ADD_FAILURE() << "no error for '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("--seeds")) << bad;
    }
  }
  EXPECT_EQ(SeedSetOf(0), "other");
  EXPECT_EQ(SeedSetOf(1), "tuning");
  EXPECT_EQ(SeedSetOf(20), "tuning");
  EXPECT_EQ(SeedSetOf(21), "other");
  EXPECT_EQ(SeedSetOf(1000), "other");
  EXPECT_EQ(SeedSetOf(1001), "validation");
  EXPECT_EQ(SeedSetOf(1020), "validation");
  EXPECT_EQ(SeedSetOf(1021), "other");
}

TEST(PlanTest, IdsRoundTrip) {
  const ParsedTrialId id = ParseTrialId(TrialId("ablations", "no_border_push", 42));
  EXPECT_EQ(id.experiment, "ablations");
  EXPECT_EQ(id.variant, "no_border_push");
  EXPECT_EQ(id.seed, 42u);
  for (const char* bad :
       {"", "e1", "e1-push", "e1-push-001", "e1-push-s", "-push-s1", "e1-push-sx"}) {
    EXPECT_THROW(ParseTrialId(bad), std::invalid_argument) << bad;
  }
}

TEST(PlanTest, ArgvAndQuoting) {
  PlanParams p;
  p.experiments = {"ablations"};
  p.trials = 1;
  const Plan plan = MakePlan(p);
  EXPECT_THAT(TrialArgv(plan.trials[0], "unused.yaml", "out/t"),
              ElementsAre("run", "--scenario", "pile", "--seed", "1", "--camera", "S_M",
                          "--backend", "organized", "--quiet", "--out", "out/t"));
  const std::vector<std::string> argv = TrialArgv(plan.trials[1], "c/no trim.yaml", "o");
  EXPECT_TRUE(Has(argv, "--config"));
  EXPECT_EQ(JoinCommand({"a", "b c", "it's", ""}), "a 'b c' 'it'\\''s' ''");
}

}  // namespace
}  // namespace pushgrasp::eval
