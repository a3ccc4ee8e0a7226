// Tests of radio/link_model and radio/link_channel: the paper's PDR curve against the reference
// table (section 2.2 of the reference behaviour), the laws every model obeys, the channels made
// from the settings (distance-only and custom), and validation messages.
#include "mcswarm/radio/link_model.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <span>

#include "mcswarm/core/error.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;

/// The PDR that `model`'s channel gives over `metres` (two nodes on the x axis).
double channel_pdr(const LinkModel& model, double metres) {
  const std::array<Vec2, 2> positions{Vec2{0.0, 0.0}, Vec2{metres, 0.0}};
  std::array<double, 2> pdr{};
  model.make_channel({.seed = 1, .node_count = 2, .scene = nullptr})->delivery_probabilities(Tick(1), NodeId(0), positions, pdr);
  return pdr[1];
}

// Section 2.2's table: PDR(d) = 0.95 / (1 + ((d - 0.5) / F)^2), k = 1/F, printed to 3 decimals,
// so every entry must agree within 5e-4. Worked examples:
//   k = 1/8, d = 8.5: x = 8 / 8 = 1,        0.95 / 2        = 0.475
//   k = 1/4, d = 3:   x = 2.5 / 4 = 0.625,  0.95 / 1.390625 = 0.6831
//   k = 1/2, d = 1.5: x = 1 / 2 = 0.5,      0.95 / 1.25     = 0.760
//   k = 1,   d = 2:   x = 1.5,              0.95 / 3.25     = 0.2923
constexpr std::array<double, 9> kDistances{0.5, 1, 1.5, 2, 3, 4, 5, 6, 8.5};
struct TableRow {
  double dropoff_factor;
  std::array<double, 9> pdr;
};
constexpr std::array<TableRow, 4> kReferenceTable{{
    {8.0, {.950, .946, .935, .918, .865, .797, .722, .645, .475}},  // k = 1/8
    {4.0, {.950, .935, .894, .833, .683, .538, .419, .329, .190}},  // k = 1/4
    {2.0, {.950, .894, .760, .608, .371, .234, .157, .111, .056}},  // k = 1/2
    {1.0, {.950, .760, .475, .292, .131, .072, .045, .030, .015}},  // k = 1
}};

TEST(PaperLinkModel, MatchesTheReferenceTableWithin5e4) {
  for (const TableRow& row : kReferenceTable) {
    const PaperLinkModel model{.pdr_max = 0.95, .d0 = 0.5, .dropoff_factor = row.dropoff_factor};
    for (std::size_t i = 0; i < kDistances.size(); ++i) {
      EXPECT_NEAR(model.delivery_probability(kDistances[i]), row.pdr[i], 5e-4)
          << "F = " << row.dropoff_factor << ", d = " << kDistances[i];
    }
  }
}

TEST(PaperLinkModel, WithKIsDropoffFactorOneOverK) {
  EXPECT_DOUBLE_EQ(PaperLinkModel::with_k(0.125).dropoff_factor, 8.0);
  EXPECT_DOUBLE_EQ(PaperLinkModel::with_k(1.0).dropoff_factor, 1.0);
  // k = 1/4 at d = 3: the same 0.6831 as the table row above.
  EXPECT_NEAR(PaperLinkModel::with_k(0.25).delivery_probability(3.0), 0.95 / 1.390625, 1e-15);
}

TEST(PaperLinkModel, DefaultsAreThePapersPdrMaxAndD0) {
  const PaperLinkModel model;
  EXPECT_EQ(model.pdr_max, 0.95);
  EXPECT_EQ(model.d0, 0.5);
}

TEST(PaperLinkModel, LawEqualsPdrMaxBelowD0EvenAtDistanceZero) {
  for (const TableRow& row : kReferenceTable) {
    const PaperLinkModel model{.dropoff_factor = row.dropoff_factor};
    for (double d = 0.0; d <= 0.5; d += 0.01) EXPECT_EQ(model.delivery_probability(d), 0.95) << d;
  }
}

TEST(PaperLinkModel, LawHalvesAtD0PlusF) {
  // x = F / F = 1, so PDR = pdr_max / 2.
  for (double f : {1.0, 2.0, 4.0, 8.0, 3.0}) {
    EXPECT_DOUBLE_EQ(PaperLinkModel{.dropoff_factor = f}.delivery_probability(0.5 + f), 0.475) << f;
  }
}

TEST(LinkModels, LawPdrNeverIncreasesWithDistanceAndStaysInUnitInterval) {
  const std::array<LinkModel, 6> models{
      LinkModel(PaperLinkModel::with_k(0.125)), LinkModel(PaperLinkModel::with_k(1.0)),
      LinkModel(PaperLinkModel{.pdr_max = 0.99, .d0 = 1.5, .dropoff_factor = 3.0}),  // the reference's code defaults
      LinkModel(PerfectLink{}), LinkModel(UnitDiscLink{}), LinkModel(UnitDiscLink{.range = 0.7, .pdr = 0.6})};
  for (const LinkModel& model : models) {
    double previous = channel_pdr(model, 0.0);
    for (double d = 0.0; d <= 20.0; d += 0.005) {
      const double pdr = channel_pdr(model, d);
      EXPECT_LE(pdr, previous) << model.name() << " at d = " << d;
      EXPECT_GE(pdr, 0.0);
      EXPECT_LE(pdr, 1.0);
      previous = pdr;
    }
  }
}

TEST(PerfectLink, DeliversAtAnyDistance) {
  EXPECT_EQ(PerfectLink{}.delivery_probability(0.0), 1.0);
  EXPECT_EQ(PerfectLink{}.delivery_probability(1e6), 1.0);
}

TEST(UnitDiscLink, PdrInsideRangeIncludingTheEdgeAndZeroBeyond) {
  const UnitDiscLink disc{.range = 1.5, .pdr = 0.8};
  EXPECT_EQ(disc.delivery_probability(0.0), 0.8);
  EXPECT_EQ(disc.delivery_probability(1.5), 0.8);
  EXPECT_EQ(disc.delivery_probability(1.5000001), 0.0);
}

TEST(LinkChannel, ADistanceModelsChannelUsesTheEuclideanDistanceBothWays) {
  // (0,0) to (3,4) is 5 m: k = 1 gives 0.95 / (1 + 4.5^2) = 0.95 / 21.25 = 0.044706.
  const LinkModel model(PaperLinkModel::with_k(1.0));
  const auto channel = model.make_channel({.seed = 1, .node_count = 3, .scene = nullptr});
  const std::array<Vec2, 3> positions{Vec2{0, 0}, Vec2{3, 4}, Vec2{0, 0.2}};
  std::array<double, 3> row{};
  channel->delivery_probabilities(Tick(7), NodeId(0), positions, row);
  EXPECT_NEAR(row[1], 0.95 / 21.25, 1e-15);
  EXPECT_EQ(row[2], 0.95);  // within d0
  EXPECT_EQ(channel->delivery_probability(Tick(7), NodeId(0), NodeId(1), positions), row[1]);
  EXPECT_EQ(channel->delivery_probability(Tick(7), NodeId(1), NodeId(0), positions), row[1]);
}

/// A custom model: PDR 0.5 on even ticks, 0.25 on odd ones, whatever the distance; it only fills
/// whole rows, so single links go through LinkChannel's default.
class AlternatingChannel final : public LinkChannel {
 public:
  void delivery_probabilities(Tick t, NodeId /*sender*/, std::span<const Vec2> /*positions*/,
                              std::span<double> pdr) override {
    for (double& p : pdr) p = t.count() % 2 == 0 ? 0.5 : 0.25;
  }
  [[nodiscard]] std::unique_ptr<LinkChannel> clone() const override { return std::make_unique<AlternatingChannel>(*this); }
};

class AlternatingModel final : public LinkModelFactory {
 public:
  [[nodiscard]] std::string describe() const override { return "alternating"; }
  [[nodiscard]] std::unique_ptr<LinkChannel> make_channel(const LinkEnvironment& environment) const override {
    made_for = environment.node_count;
    return std::make_unique<AlternatingChannel>();
  }
  mutable std::size_t made_for = 0;
};

TEST(LinkChannel, ACustomModelMakesTheChannelAndSeesTheTick) {
  const auto factory = std::make_shared<AlternatingModel>();
  const LinkModel model(CustomLinkModel{factory});
  EXPECT_EQ(model.name(), "custom");
  const auto channel = model.make_channel({.seed = 1, .node_count = 4, .scene = nullptr});
  EXPECT_EQ(factory->made_for, 4u);
  const std::array<Vec2, 4> positions{};
  EXPECT_EQ(channel->delivery_probability(Tick(2), NodeId(0), NodeId(3), positions), 0.5);
  EXPECT_EQ(channel->clone()->delivery_probability(Tick(3), NodeId(3), NodeId(0), positions), 0.25);
}

TEST(LinkChannel, ACustomModelWithoutAFactoryIsAnError) {
  EXPECT_THROW((void)LinkModel(CustomLinkModel{}).make_channel({.seed = 1, .node_count = 2, .scene = nullptr}), Error);
}

TEST(LinkModel, DefaultIsThePapersModelAndNamesAreStable) {
  EXPECT_EQ(LinkModel().name(), "paper");
  EXPECT_EQ(LinkModel(PerfectLink{}).name(), "perfect");
  EXPECT_EQ(LinkModel(UnitDiscLink{}).name(), "unit-disc");
}

TEST(LinkModel, ValidateNamesTheKeyPath) {
  const auto message = [](const LinkModel& model) {
    try {
      model.validate("radio.link");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message(PaperLinkModel{.pdr_max = 1.5}), HasSubstr("radio.link.pdr_max must be in (0, 1]"));
  EXPECT_THAT(message(PaperLinkModel{.pdr_max = 0.0}), HasSubstr("radio.link.pdr_max"));
  EXPECT_THAT(message(PaperLinkModel{.d0 = -1}), HasSubstr("radio.link.d0"));
  EXPECT_THAT(message(PaperLinkModel{.dropoff_factor = 0}), HasSubstr("radio.link.dropoff_factor"));
  EXPECT_THAT(message(UnitDiscLink{.range = -1}), HasSubstr("radio.link.range"));
  EXPECT_THAT(message(UnitDiscLink{.pdr = 2}), HasSubstr("radio.link.pdr must"));
  EXPECT_EQ(message(PaperLinkModel{}), "no error");
  EXPECT_EQ(message(PerfectLink{}), "no error");
}

}  // namespace
}  // namespace mcswarm
