// Tests of app/cohesion_policy: the weight of each policy, the mixed-criticality window, custom
// policies, the table and name parsing.
#include "mcswarm/app/cohesion_policy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <set>
#include <string>

#include "mcswarm/core/error.hpp"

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

TEST(CohesionPolicies, TableHasUniqueNamesAndAliasesInVariantOrder) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < kCohesionPolicies.size(); ++i) {
    const auto& info = kCohesionPolicies[i];
    EXPECT_EQ(info.policy.index(), i);
    EXPECT_TRUE(names.insert(std::string(info.name)).second) << info.name;
    EXPECT_TRUE(names.insert(std::string(info.alias)).second) << info.alias;
    EXPECT_FALSE(info.description.empty());
    EXPECT_FALSE(info.parameters.empty());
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
