// Tests of the simulation's open seams: a swarm controller and a link model supplied by code,
// observers, copies of a simulation, and the checks at the seams that turn a caller's bad data into
// Errors instead of aborts.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "mcswarm/app/explorer_swarm.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/sim/simulation.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;

SimulationSettings short_run(int seconds, std::uint64_t seed = 2) {
  SimulationSettings settings;
  settings.seed = seed;
  settings.duration = seconds_to_ticks(seconds);
  return settings;
}

std::string series_bytes(const std::vector<SecondSample>& series) {
  std::string bytes;
  for (const auto& sample : series) bytes += metric_csv_fields(sample) + "\n";
  return bytes;
}

/// Every robot turns on the spot at a fixed speed and, once a second, queues one message into the
/// MAC's first buffer; it records what it perceived.
class SpinAndTalk final : public SwarmController {
 public:
  SpinAndTalk(std::size_t robots, double speed, BufferId buffer) : speed_(speed), buffer_(buffer), heard_(robots, 0) {}

  void step(std::span<const Perception> perceptions, std::span<ControlOutput> outputs) override {
    ++steps_;
    for (std::size_t i = 0; i < perceptions.size(); ++i) {
      outputs[i].wheels = {-speed_, speed_};
      if (perceptions[i].received != nullptr) ++heard_[i];
      if (perceptions[i].now.count() % kTicksPerSecond == static_cast<std::int64_t>(i)) {
        Payload payload;
        payload.size = 1;
        payload.bytes[0] = static_cast<std::uint8_t>(i);
        outputs[i].messages.push(buffer_, payload);
      }
    }
  }
  [[nodiscard]] std::unique_ptr<SwarmController> clone() const override { return std::make_unique<SpinAndTalk>(*this); }

  std::int64_t steps_ = 0;
  double speed_;
  BufferId buffer_;
  std::vector<std::uint64_t> heard_;
};

class SpinAndTalkFactory final : public ControllerFactory {
 public:
  explicit SpinAndTalkFactory(double speed) : speed_(speed) {}
  [[nodiscard]] std::string name() const override { return "spin-and-talk"; }
  [[nodiscard]] std::unique_ptr<SwarmController> make(const ControllerContext& context) const override {
    return std::make_unique<SpinAndTalk>(context.robots.size(), speed_, context.mac.buffer_id("position"));
  }

 private:
  double speed_;
};

TEST(ControllerSeam, ACustomControllerDrivesEveryRobotAndItsMessagesAreQueued) {
  SimulationSettings settings = short_run(5);
  settings.controller = std::make_shared<SpinAndTalkFactory>(0.05);
  Simulation simulation(settings);
  simulation.run();
  const auto& controller = dynamic_cast<const SpinAndTalk&>(*simulation.state().controller);
  EXPECT_EQ(controller.steps_, 500);
  for (std::size_t i = 0; i < simulation.spec().robot_count(); ++i) {
    // Spinning on the spot: the robot stays (almost) where it started and its heading changed.
    EXPECT_NEAR(simulation.state().bodies[i].pose.position.x, simulation.spec().arena.robots[i].position.x, 1e-9);
    EXPECT_NE(simulation.state().bodies[i].pose.yaw, simulation.spec().arena.robots[i].pose().yaw);
    // One message a second, each accepted by the MAC.
    EXPECT_EQ(simulation.state().macs[i].buffer_counters(BufferId(0)).queued, 5u);
    EXPECT_GT(controller.heard_[i], 0u);
  }
  // No maps: coverage is 0, the MAC metrics are there.
  EXPECT_EQ(simulation.series().back().coverage, 0.0);
  EXPECT_GT(simulation.series().back().messages_sent, 0u);
}

/// A controller that breaks the rules in the way it is told to, at tick 3.
class RuleBreaker final : public SwarmController {
 public:
  enum class Fault { kTooFast, kNotANumber, kNoSuchBuffer, kEmptyPayload, kTooManyMessages };
  explicit RuleBreaker(Fault fault) : fault_(fault) {}
  void step(std::span<const Perception> perceptions, std::span<ControlOutput> outputs) override {
    if (perceptions[0].now != Tick(3)) return;
    ControlOutput& out = outputs[4];
    Payload payload;
    payload.size = 1;
    switch (fault_) {
      case Fault::kTooFast: out.wheels = {0.2, 0.0}; break;
      case Fault::kNotANumber: out.wheels = {0.0, std::nan("")}; break;
      case Fault::kNoSuchBuffer: out.messages.push(BufferId(7), payload); break;
      case Fault::kEmptyPayload: out.messages.push(BufferId(0), Payload{}); break;
      case Fault::kTooManyMessages:
        for (std::size_t i = 0; i <= OutgoingMessages::kCapacity; ++i) out.messages.push(BufferId(0), payload);
        break;
    }
  }
  [[nodiscard]] std::unique_ptr<SwarmController> clone() const override { return std::make_unique<RuleBreaker>(*this); }

 private:
  Fault fault_;
};

class RuleBreakerFactory final : public ControllerFactory {
 public:
  explicit RuleBreakerFactory(RuleBreaker::Fault fault) : fault_(fault) {}
  [[nodiscard]] std::string name() const override { return "rule-breaker"; }
  [[nodiscard]] std::unique_ptr<SwarmController> make(const ControllerContext&) const override {
    return std::make_unique<RuleBreaker>(fault_);
  }

 private:
  RuleBreaker::Fault fault_;
};

std::string error_of_run(RuleBreaker::Fault fault) {
  SimulationSettings settings = short_run(1);
  settings.controller = std::make_shared<RuleBreakerFactory>(fault);
  Simulation simulation(settings);
  try {
    simulation.run();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(ControllerSeam, OutputsARobotCannotCarryOutAreErrorsNamingTheRobotAndTheTick) {
  EXPECT_THAT(error_of_run(RuleBreaker::Fault::kTooFast), HasSubstr("node4 at tick 3: wheel speeds (0.2, 0)"));
  EXPECT_THAT(error_of_run(RuleBreaker::Fault::kNotANumber), HasSubstr("node4 at tick 3: wheel speeds"));
  EXPECT_THAT(error_of_run(RuleBreaker::Fault::kNoSuchBuffer), HasSubstr("node4 at tick 3: message for MAC buffer 7"));
  EXPECT_THAT(error_of_run(RuleBreaker::Fault::kEmptyPayload), HasSubstr("node4 at tick 3: an empty payload"));
  EXPECT_THAT(error_of_run(RuleBreaker::Fault::kTooManyMessages), HasSubstr("more than 16 messages"));
}

TEST(ControllerSeam, AFactoryThatMakesNothingIsAnError) {
  class Nothing final : public ControllerFactory {
   public:
    [[nodiscard]] std::string name() const override { return "nothing"; }
    [[nodiscard]] std::unique_ptr<SwarmController> make(const ControllerContext&) const override { return nullptr; }
  };
  SimulationSettings settings = short_run(1);
  settings.controller = std::make_shared<Nothing>();
  try {
    Simulation simulation(settings);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("controller 'nothing' made no controller"));
  }
}

TEST(ControllerSeam, TheDefaultControllerIsTheExplorer) {
  const Simulation simulation(short_run(1));
  EXPECT_NE(dynamic_cast<const ExplorerSwarm*>(simulation.state().controller.get()), nullptr);
  ASSERT_NE(simulation.state().controller->map(NodeId(3)), nullptr);
  EXPECT_EQ(simulation.state().controller->target(NodeId(3)), simulation.spec().truth.grid().cell_of(simulation.spec().arena.robots[3].position));
}

TEST(Simulation, ACopyHasTheSameFutureAndDoesNotDisturbTheOriginal) {
  Simulation original(short_run(60));
  original.run_until(Tick(2000));
  Simulation branch = original.copy();
  branch.run();
  original.run();
  EXPECT_EQ(series_bytes(branch.series()), series_bytes(original.series()));
  // And both equal a run that was never copied.
  Simulation straight(short_run(60));
  straight.run();
  EXPECT_EQ(series_bytes(straight.series()), series_bytes(original.series()));
}

TEST(Simulation, ACopyIsIndependent) {
  Simulation original(short_run(10));
  original.run_until(Tick(300));
  Simulation branch = original.copy();
  branch.run_until(Tick(600));
  EXPECT_EQ(original.now(), Tick(300));
  EXPECT_EQ(original.series().size(), 3u);
  EXPECT_EQ(branch.series().size(), 6u);
}

TEST(Simulation, ObserversRunAfterTheStepsOfTheirTicks) {
  Simulation simulation(short_run(3));
  std::vector<std::int64_t> every_second;
  std::int64_t every_tick = 0;
  simulation.add_observer(Ticks(100), [&](const SimulationSpec&, const SimulationState& state) {
    every_second.push_back(state.now.count());
    EXPECT_EQ(state.series.size(), static_cast<std::size_t>(state.now.count() / 100));  // this second's sample is in
  });
  simulation.add_observer(Ticks(1), [&](const SimulationSpec&, const SimulationState&) { ++every_tick; });
  simulation.run();
  EXPECT_EQ(every_second, (std::vector<std::int64_t>{100, 200, 300}));
  EXPECT_EQ(every_tick, 300);
  EXPECT_THROW(simulation.add_observer(Ticks(0), [](const SimulationSpec&, const SimulationState&) {}), Error);
}

TEST(Simulation, AfterAStepEachMapsChangeLogHoldsThatTicksChanges) {
  Simulation simulation(short_run(2));
  std::size_t changes = 0;
  simulation.add_observer(Ticks(1), [&](const SimulationSpec& spec, const SimulationState& state) {
    for (const RobotStart& robot : spec.arena.robots) changes += state.controller->map(robot.id)->changes().size();
  });
  simulation.run();
  // Every change of every map was seen exactly once: it is in the map's known count.
  std::size_t known = 0;
  for (const RobotStart& robot : simulation.spec().arena.robots)
    known += static_cast<std::size_t>(simulation.state().controller->map(robot.id)->known_count());
  EXPECT_GE(changes, known);
  EXPECT_GT(known, 0u);
}

/// A link model supplied by code: perfect delivery, but only in ticks it likes; it counts its rows.
class EveryOtherTick final : public LinkChannel {
 public:
  void delivery_probabilities(Tick t, NodeId /*sender*/, std::span<const Vec2> /*positions*/,
                              std::span<double> pdr) override {
    ++rows;
    for (double& p : pdr) p = t.count() % 20 < 10 ? 1.0 : 0.0;
  }
  [[nodiscard]] std::unique_ptr<LinkChannel> clone() const override { return std::make_unique<EveryOtherTick>(*this); }
  std::int64_t rows = 0;
};

class EveryOtherTickModel final : public LinkModelFactory {
 public:
  [[nodiscard]] std::string describe() const override { return "every other round"; }
  [[nodiscard]] std::unique_ptr<LinkChannel> make_channel(const LinkEnvironment& environment) const override {
    EXPECT_NE(environment.scene, nullptr);  // the simulation hands its scene to the channel
    EXPECT_EQ(environment.node_count, 10u);
    return std::make_unique<EveryOtherTick>();
  }
};

TEST(LinkSeam, ACustomLinkModelDecidesTheDeliveriesOnceASenderPerTick) {
  SimulationSettings settings = short_run(2);
  settings.link = CustomLinkModel{std::make_shared<EveryOtherTickModel>()};
  Simulation simulation(settings);
  std::int64_t delivered_in_quiet_ticks = 0;
  simulation.add_observer(Ticks(1), [&](const SimulationSpec&, const SimulationState& state) {
    if (state.now.count() % 20 < 10) return;
    for (const Reception& r : state.received) delivered_in_quiet_ticks += r.frame.has_value() ? 1 : 0;
  });
  simulation.run();
  EXPECT_EQ(delivered_in_quiet_ticks, 0);
  EXPECT_EQ(dynamic_cast<const EveryOtherTick&>(simulation.state().medium.channel()).rows, 200);  // one sender per tick
}

}  // namespace
}  // namespace mcswarm
