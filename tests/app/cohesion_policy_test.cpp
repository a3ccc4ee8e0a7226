// Tests of app/cohesion_policy: the weight of each policy, the mixed-criticality window, the
// predictive policy's threshold on the closed-form deadline prediction and its binding to the
// run's radio, custom policies, the table and name parsing.
#include "mcswarm/app/cohesion_policy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "mcswarm/analysis/attempt_distribution.hpp"
#include "mcswarm/app/exploration_map.hpp"
#include "mcswarm/app/target_selection.hpp"
#include "mcswarm/core/error.hpp"
#include "../test_support.hpp"

namespace mcswarm {
namespace {

/// The weight of `policy` for node 0 at tick `now` with its MAC last in HI at `last_hi`.
std::optional<double> weight_at(const CohesionPolicy& policy, Tick now, std::optional<Tick> last_hi) {
  return cohesion_weight(policy, CohesionContext{.robot = NodeId(0), .now = now, .last_hi = last_hi});
}

TEST(CohesionWeight, NoneIsAlwaysOff) {
  EXPECT_FALSE(weight_at(NoCohesion{}, Tick(10), Tick(10)).has_value());
  EXPECT_FALSE(weight_at(NoCohesion{}, Tick(10), std::nullopt).has_value());
}

TEST(CohesionWeight, ConstantAndHalfAreAlwaysOnWithTheirCoefficient) {
  EXPECT_EQ(weight_at(ConstantCohesion{}, Tick(1), std::nullopt), 8.0);
  EXPECT_EQ(weight_at(HalfCohesion{}, Tick(1), std::nullopt), 1.0);  // 8 (d/2)^3 = 1 d^3
  EXPECT_EQ(weight_at(ConstantCohesion{2.5}, Tick(1), Tick(1)), 2.5);
}

TEST(CohesionWeight, MixedIsOffBeforeTheFirstHi) {
  // The reference's lastHC starts at 2^31, so t - lastHC is huge: off, however late it is.
  EXPECT_FALSE(weight_at(MixedCriticalityCohesion{}, Tick(1), std::nullopt).has_value());
  EXPECT_FALSE(weight_at(MixedCriticalityCohesion{}, Tick(120000), std::nullopt).has_value());
}

TEST(CohesionWeight, MixedIsOnWhileTheLastHiIsUnder300TicksOld) {
  const MixedCriticalityCohesion mixed;
  EXPECT_EQ(weight_at(mixed, Tick(1000), Tick(1000)), 8.0);  // HI in this very tick: 0 < 300
  EXPECT_EQ(weight_at(mixed, Tick(1299), Tick(1000)), 8.0);  // 299 < 300
  EXPECT_FALSE(weight_at(mixed, Tick(1300), Tick(1000)).has_value());  // 300 is not < 300
}

TEST(CohesionWeight, MixedWindowLaw) {
  const MixedCriticalityCohesion mixed{8.0, Ticks{37}};
  for (std::int64_t last = 1; last < 200; last += 13) {
    for (std::int64_t now = last; now < last + 100; ++now) {
      const bool on = weight_at(mixed, Tick(now), Tick(last)).has_value();
      ASSERT_EQ(on, now - last < 37) << "last HI " << last << ", now " << now;
    }
  }
}

/// What a robot at `self` knows when the others last said they were at `others`.
KnownRobots known_at(const std::vector<Vec2>& others) {
  KnownRobots known;
  for (std::size_t i = 0; i < others.size(); ++i) {
    known.update({NodeId(static_cast<std::uint16_t>(i + 1)), kPaperGrid.cell_of(others[i]), kPaperGrid.cell_of(others[i])});
  }
  return known;
}

std::optional<double> predictive_weight(const PredictiveCohesion& policy, Vec2 self, const std::vector<Vec2>& others) {
  const KnownRobots known = known_at(others);
  return cohesion_weight(policy, CohesionContext{.robot = NodeId(0), .now = Tick(50), .pose = Pose{self, 0.0}, .known = &known});
}

/// Nine peers on a ring of `radius` metres round the origin (on cell centres).
std::vector<Vec2> ring(double radius) {
  std::vector<Vec2> others;
  for (int i = 0; i < 9; ++i) {
    const double a = 2.0 * 3.14159265358979 * i / 9.0;
    others.push_back(kPaperGrid.cell_centre(kPaperGrid.cell_of({radius * std::cos(a), radius * std::sin(a)})));
  }
  return others;
}

TEST(PredictiveCohesion, IsOffWhenThePeersAreCloseAndOnWhenTheyAreFar) {
  // Paper link at k = 1/4: within 0.5 m PDR = 0.95, q = 0.9025, P(T > 7) = 1 - (1 - 0.0975^7)^9
  // = 7.6e-7; at 3 m PDR = 0.95 / (1 + (2.5/4)^2) = 0.683, q = 0.467, P(T > 7) = 1 - (1 - 0.533^7)^9
  // = 0.105. The default threshold is 0.01.
  const PredictiveCohesion policy;
  EXPECT_FALSE(predictive_weight(policy, {0, 0}, ring(0.3)).has_value());
  EXPECT_EQ(predictive_weight(policy, {0, 0}, ring(3.0)), 8.0);
  const double q = (0.95 / (1.0 + 0.625 * 0.625)) * (0.95 / (1.0 + 0.625 * 0.625));
  const double by_hand = 1.0 - std::pow(1.0 - std::pow(1.0 - q, 7), 9);
  EXPECT_NEAR(by_hand, 0.105, 5e-4);
  const std::vector<double> three_metres(9, 3.0);
  EXPECT_NEAR(analysis::predicted_deadline_miss(three_metres, PaperLinkModel::with_k(0.25)), by_hand, 1e-12);
}

TEST(PredictiveCohesion, PredictsOverEveryPeerOfTheLargestSwarm) {
  // 1023 peers, 9 acks needed. On the ring at 3 m that turns the policy on with nine peers
  // (P(miss) = 0.105, above), a hundred times as many peers make the nine acks near certain; only
  // links a hundred times weaker (PDR 0.0069 at 3 m: 0.34 acks expected per message) bring it back.
  const PredictiveCohesion policy;
  std::vector<Vec2> many;
  for (std::size_t i = 0; i < analysis::kMaxPeers; ++i) many.push_back(ring(3.0)[i % 9]);
  EXPECT_EQ(predictive_weight(policy, {0, 0}, ring(3.0)), 8.0);
  EXPECT_FALSE(predictive_weight(policy, {0, 0}, many).has_value());
  PredictiveCohesion faint = policy;
  PaperLinkModel link = PaperLinkModel::with_k(1.0);
  link.pdr_max = 0.05;
  faint.link = link;
  EXPECT_EQ(predictive_weight(faint, {0, 0}, many), 8.0);
}

TEST(PredictiveCohesion, AppliesExactlyWhileThePredictionExceedsTheThreshold) {
  // The distances are the robot's to the centres of the cells the others said they were in.
  const Vec2 self{0.03, -0.04};
  for (const double threshold : {1e-4, 1e-3, 1e-2, 0.1}) {
    PredictiveCohesion policy{.coefficient = 3.0, .threshold = threshold};
    for (double radius = 0.2; radius < 4.0; radius += 0.1) {
      const std::vector<Vec2> others = ring(radius);
      std::vector<double> distances;
      for (const Vec2 o : others) distances.push_back(std::sqrt(squared_norm(kPaperGrid.cell_centre(kPaperGrid.cell_of(o)) - self)));
      const double miss = analysis::predicted_deadline_miss(distances, policy.link, policy.prediction);
      const std::optional<double> w = predictive_weight(policy, self, others);
      EXPECT_EQ(w.has_value(), miss > threshold) << "threshold " << threshold << ", radius " << radius << ", miss " << miss;
      if (w) {
        EXPECT_EQ(*w, 3.0);
      }
    }
  }
}

TEST(PredictiveCohesion, IsOnWhileTheRobotKnowsFewerPeersThanTheAcksItNeeds) {
  // Fewer known robots than target acks: no message can be confirmed as far as the robot knows.
  std::vector<Vec2> eight = ring(0.3);
  eight.pop_back();
  EXPECT_EQ(predictive_weight(PredictiveCohesion{}, {0, 0}, eight), 8.0);
  EXPECT_EQ(predictive_weight(PredictiveCohesion{}, {0, 0}, {}), 8.0);
}

TEST(PredictiveCohesion, TheWeakerTheRadioTheSoonerItApplies) {
  // The same formation at k = 1/8 and k = 1: off with the strong radio, on with the weak one.
  PredictiveCohesion strong;
  strong.link = PaperLinkModel::with_k(0.125);
  PredictiveCohesion weak;
  weak.link = PaperLinkModel::with_k(1.0);
  EXPECT_FALSE(predictive_weight(strong, {0, 0}, ring(1.0)).has_value());
  EXPECT_EQ(predictive_weight(weak, {0, 0}, ring(1.0)), 8.0);
}

TEST(PredictiveCohesion, BindToRadioTakesTheRunsLinkAndPositionBuffer) {
  MixedCriticalitySettings mac;
  mac.buffers = {{.name = "coverage", .criticality = Criticality::kHi, .ttl = std::nullopt, .target_acks = 5},
                 {.name = "position", .criticality = Criticality::kHi, .ttl = Ticks(60), .target_acks = 4}};
  const CohesionPolicy bound = bind_to_radio(PredictiveCohesion{.threshold = 0.2}, PaperLinkModel::with_k(0.125), mac, 6);
  const auto& p = std::get<PredictiveCohesion>(bound);
  EXPECT_EQ(p.threshold, 0.2);
  EXPECT_EQ(std::get<PaperLinkModel>(p.link).dropoff_factor, 8.0);
  EXPECT_EQ(p.prediction.deadline, Ticks(60));
  EXPECT_EQ(p.prediction.target_acks, 4u);
  EXPECT_EQ(p.prediction.table_length, 6u);
  mac.slot_table = SlotTable::one_slot_per_node(8);
  EXPECT_EQ(std::get<PredictiveCohesion>(bind_to_radio(PredictiveCohesion{}, PerfectLink{}, mac, 8)).prediction.table_length, 8u);
  // Other policies are left as they are.
  EXPECT_EQ(std::get<MixedCriticalityCohesion>(bind_to_radio(MixedCriticalityCohesion{2.0, Ticks(7)}, PerfectLink{}, mac, 6)).window,
            Ticks(7));
}

TEST(PredictiveCohesion, BindToRadioRefusesWhatItCannotPredict) {
  using mcswarm::testing::failure_of;
  MixedCriticalitySettings no_ttl;
  no_ttl.buffers = {{.name = "position", .criticality = Criticality::kHi, .ttl = std::nullopt, .target_acks = 9}};
  EXPECT_NE(failure_of([&] { (void)bind_to_radio(PredictiveCohesion{}, PerfectLink{}, no_ttl, 10); }).find("ttl_ticks"),
            std::string::npos);
  EXPECT_NE(failure_of([&] { (void)bind_to_radio(PredictiveCohesion{}, PerfectLink{}, NaiveBroadcastSettings{}, 10); })
                .find("mixed-criticality"),
            std::string::npos);
  class Factory final : public LinkModelFactory {
   public:
    [[nodiscard]] std::string describe() const override { return "test"; }
    [[nodiscard]] std::unique_ptr<LinkChannel> make_channel(const LinkEnvironment&) const override { return nullptr; }
  };
  const LinkModel custom = CustomLinkModel{std::make_shared<Factory>()};
  EXPECT_NE(failure_of([&] { (void)bind_to_radio(PredictiveCohesion{}, custom, MixedCriticalitySettings{}, 10); })
                .find("distance only"),
            std::string::npos);
  // Every swarm size a run takes: the largest binds and predicts over all its peers.
  MixedCriticalitySettings paper;
  paper.buffers = {{.name = "position", .criticality = Criticality::kHi, .ttl = Ticks(60), .target_acks = 9}};
  const CohesionPolicy bound = bind_to_radio(PredictiveCohesion{}, PerfectLink{}, paper, kMaxRadioNodes);
  EXPECT_EQ(std::get<PredictiveCohesion>(bound).prediction.table_length, kMaxRadioNodes);
}

TEST(CohesionPolicies, TableHasUniqueNamesAndAliasesInVariantOrder) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < kCohesionPolicies.size(); ++i) {
    const auto& info = kCohesionPolicies[i];
    EXPECT_EQ(info.policy.index(), i);
    EXPECT_TRUE(names.insert(std::string(info.name)).second) << info.name;
    EXPECT_TRUE(names.insert(std::string(info.alias)).second) << info.alias;
    EXPECT_FALSE(info.description.empty());
  }
}

TEST(ParseCohesionPolicy, AcceptsNamesAndTheReferenceAliases) {
  EXPECT_TRUE(std::holds_alternative<NoCohesion>(parse_cohesion_policy("none")));
  EXPECT_TRUE(std::holds_alternative<NoCohesion>(parse_cohesion_policy("nc")));
  EXPECT_TRUE(std::holds_alternative<ConstantCohesion>(parse_cohesion_policy("constant")));
  EXPECT_TRUE(std::holds_alternative<ConstantCohesion>(parse_cohesion_policy("cc")));
  EXPECT_TRUE(std::holds_alternative<HalfCohesion>(parse_cohesion_policy("half")));
  EXPECT_TRUE(std::holds_alternative<HalfCohesion>(parse_cohesion_policy("hc")));
  EXPECT_TRUE(std::holds_alternative<MixedCriticalityCohesion>(parse_cohesion_policy("mixed")));
  const CohesionPolicy mc = parse_cohesion_policy("mc");
  ASSERT_TRUE(std::holds_alternative<MixedCriticalityCohesion>(mc));
  EXPECT_EQ(std::get<MixedCriticalityCohesion>(mc).window, Ticks{300});
  EXPECT_EQ(std::get<MixedCriticalityCohesion>(mc).coefficient, 8.0);
  EXPECT_TRUE(std::holds_alternative<PredictiveCohesion>(parse_cohesion_policy("predictive")));
  const CohesionPolicy pc = parse_cohesion_policy("pc");
  ASSERT_TRUE(std::holds_alternative<PredictiveCohesion>(pc));
  EXPECT_EQ(std::get<PredictiveCohesion>(pc).threshold, 0.01);
  EXPECT_EQ(std::get<PredictiveCohesion>(pc).prediction.deadline, Ticks(80));
}

TEST(ParseCohesionPolicy, UnknownNameListsTheValidOnes) {
  try {
    parse_cohesion_policy("Mixed");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("\"Mixed\""), std::string::npos) << message;
    for (const auto& info : kCohesionPolicies) {
      EXPECT_NE(message.find(std::string(info.name)), std::string::npos) << message;
      EXPECT_NE(message.find(std::string(info.alias)), std::string::npos) << message;
    }
  }
}

TEST(CohesionPolicyInfo, FindsTheRowOfAPolicy) {
  EXPECT_EQ(cohesion_policy_info(MixedCriticalityCohesion{4.0, Ticks{10}})->name, "mixed");
  EXPECT_EQ(cohesion_policy_info(NoCohesion{})->alias, "nc");
}

/// A custom policy: cohesion while the robot's MAC has failed more often than `threshold` times
/// (it records what it was asked, to show that the context arrives as given).
class FailureCountCohesion final : public CohesionFunction {
 public:
  explicit FailureCountCohesion(double coefficient) : coefficient_(coefficient) {}
  [[nodiscard]] std::string name() const override { return "failure-count"; }
  [[nodiscard]] std::optional<double> weight(const CohesionContext& context) const override {
    asked_robot = context.robot;
    if (context.mac_counters == nullptr || context.mac_counters->retransmissions < 3) return std::nullopt;
    return coefficient_;
  }
  mutable NodeId asked_robot{};

 private:
  double coefficient_;
};

TEST(CustomCohesion, IsAskedWithTheContextAndItsAnswerIsUsed) {
  const auto function = std::make_shared<FailureCountCohesion>(2.0);
  const CohesionPolicy policy = CustomCohesion{function};
  MacCounters counters;
  CohesionContext context{.robot = NodeId(7), .now = Tick(10), .mac_counters = &counters};
  EXPECT_FALSE(cohesion_weight(policy, context).has_value());
  EXPECT_EQ(function->asked_robot, NodeId(7));
  counters.retransmissions = 3;
  EXPECT_EQ(cohesion_weight(policy, context), 2.0);
}

TEST(CustomCohesion, ANonFiniteCoefficientIsAnErrorNamingThePolicyAndTheRobot) {
  const CohesionPolicy policy = CustomCohesion{std::make_shared<FailureCountCohesion>(std::nan(""))};
  MacCounters counters{.retransmissions = 5};
  try {
    (void)cohesion_weight(policy, CohesionContext{.robot = NodeId(3), .now = Tick(42), .mac_counters = &counters});
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'failure-count'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("node3 at tick 42"), std::string::npos) << e.what();
  }
}

TEST(CustomCohesion, IsRecordedUnderItsOwnNameAndHasNoTableRow) {
  const CohesionPolicy policy = CustomCohesion{std::make_shared<FailureCountCohesion>(1.0)};
  EXPECT_EQ(cohesion_policy_name(policy), "failure-count");
  EXPECT_EQ(cohesion_policy_info(policy), nullptr);
  EXPECT_EQ(cohesion_policy_name(HalfCohesion{}), "half");
}

}  // namespace
}  // namespace mcswarm
