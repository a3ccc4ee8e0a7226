// Tests of app/explorer_controller: scripted scenarios driving the controller with synthetic
// perceptions (no physics, no radio), tick by tick, with the expected state and messages worked out
// from the reference's control step (reference behaviour, section 4.4).
//
// Unless a test says otherwise the robot is node0, starts at (0, 0) heading +x (goal = prev = the
// cell (30, 30)), nothing is known, cohesion is off, and rangefinders read 0.1 (nothing hit).
#include "mcswarm/app/explorer_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "mcswarm/core/error.hpp"

namespace mcswarm {
namespace {

using S = CellStatus;

/// A queued message, decoded.
struct Sent {
  BufferId buffer;
  DecodedMessage message;
};

std::vector<Sent> sent(const ControlOutput& out) {
  std::vector<Sent> result;
  for (const OutgoingMessage& m : out.messages) result.push_back({m.buffer, decode(m.payload, kPaperGrid)});
  return result;
}

void expect_coverage(const Sent& s, CellIndex cell, S status) {
  EXPECT_EQ(s.buffer, ExplorerBuffers{}.coverage);
  ASSERT_TRUE(std::holds_alternative<CoverageMessage>(s.message));
  EXPECT_EQ(std::get<CoverageMessage>(s.message), (CoverageMessage{cell, status}));
}

void expect_position(const Sent& s, std::int64_t now, CellIndex current, CellIndex target) {
  EXPECT_EQ(s.buffer, ExplorerBuffers{}.position);
  ASSERT_TRUE(std::holds_alternative<PositionMessage>(s.message));
  EXPECT_EQ(std::get<PositionMessage>(s.message), (PositionMessage{NodeId(0), Tick(now + 100000), current, target}));
}

/// A payload as the radio hands it over (from node 9, whose identity the explorer does not use).
ReceivedMessage radio(const Payload& payload) {
  return ReceivedMessage{.sender = NodeId(9), .buffer = BufferId(0), .queue_tick = Tick(0), .payload = payload};
}

Perception at(std::int64_t t, Vec2 position, double yaw = 0.0) {
  Perception p;
  p.now = Tick(t);
  p.pose = {position, yaw};
  return p;
}

class Explorer : public ::testing::Test {
 protected:
  ExplorerController make(CohesionPolicy cohesion = NoCohesion{}, Vec2 start = {0.0, 0.0}) const {
    return ExplorerController(NodeId(0), {start, 0.0}, settings, cohesion, spec);
  }
  /// The first arrival of the base robot at tick 1: (30, 30) becomes Free, the new goal is (31, 30).
  ControlOutput arrive_first(ExplorerController& robot) const { return robot.step(at(1, {0.0, 0.0})); }

  ExplorerSettings settings;
  PiPuckSpec spec;
};

TEST_F(Explorer, StartsWithGoalAndPrevAtItsOwnCellAndWheelsStopped) {
  const ExplorerController robot = make(NoCohesion{}, {-1.04050363318781, 0.997845388932005});
  EXPECT_EQ(robot.goal(), (CellIndex{20, 40}));
  EXPECT_EQ(robot.prev(), (CellIndex{20, 40}));
  EXPECT_EQ(robot.wheels(), (WheelCommand{0.0, 0.0}));
  EXPECT_EQ(robot.stuck(), 0);
  EXPECT_EQ(robot.goal_stuck(), 0);
  EXPECT_TRUE(robot.known_robots().empty());
  EXPECT_TRUE(robot.bad_cells().empty());
  EXPECT_FALSE(robot.last_hi().has_value());
  EXPECT_EQ(robot.map().known_count(), 0);
}

TEST_F(Explorer, ADefaultPerceptionSeesNothing) {
  for (double r : Perception{}.ranges) EXPECT_EQ(r, spec.rangefinder_range);
}

TEST_F(Explorer, StartOffTheMapIsAnError) { EXPECT_THROW(make(NoCohesion{}, {3.2, 0.0}), Error); }

// Walls beyond the map (arena.half_extent > 3.05) let a robot drive off it: bad input, an Error.
TEST_F(Explorer, LeavingTheMapIsAnError) {
  ExplorerController robot = make(NoCohesion{}, {3.0, 0.0});
  EXPECT_THROW(robot.step(at(7, {3.2, 0.0})), Error);
}

TEST_F(Explorer, BuffersArePositionFirstUnlessToldOtherwise) {
  EXPECT_EQ(ExplorerBuffers{}.position, BufferId(0));
  EXPECT_EQ(ExplorerBuffers{}.coverage, BufferId(1));
  ExplorerController robot(NodeId(0), {{0.0, 0.0}, 0.0}, settings, NoCohesion{}, spec,
                           ExplorerBuffers{.position = BufferId(3), .coverage = BufferId(2)});
  const auto messages = sent(arrive_first(robot));
  ASSERT_EQ(messages.size(), 2u);
  EXPECT_EQ(messages[0].buffer, BufferId(2));  // the Free cell
  EXPECT_EQ(messages[1].buffer, BufferId(3));  // the new goal
}

TEST_F(Explorer, ArrivalMarksTheCellFreeAndSendsOneCoverageThenOnePositionMessage) {
  ExplorerController robot = make();
  const ControlOutput out = arrive_first(robot);
  EXPECT_EQ(robot.map().status({30, 30}), S::kFree);
  EXPECT_EQ(robot.map().frontier_count(), 8);
  // Decision around (30, 30), heading +x: (31, 30) scores 10 + 0.1 (see target_selection_test).
  EXPECT_EQ(robot.goal(), (CellIndex{31, 30}));
  EXPECT_EQ(robot.prev(), (CellIndex{30, 30}));
  EXPECT_EQ(robot.stuck(), 0);
  EXPECT_EQ(robot.goal_stuck(), 0);
  const auto messages = sent(out);
  ASSERT_EQ(messages.size(), 2u);
  expect_coverage(messages[0], {30, 30}, S::kFree);
  expect_position(messages[1], 1, {30, 30}, {31, 30});  // expiry = 1 + 100000
  // Steering: the goal centre (0.1, 0) is straight ahead, 0.1 m away: full speed on both wheels.
  EXPECT_EQ(out.wheels, (WheelCommand{0.1, 0.1}));
  EXPECT_EQ(robot.counters().decisions, 1u);
}

TEST_F(Explorer, AReusedOutputHoldsOnlyTheLatestStep) {
  // The simulation passes the same output to every step: the arrival's two messages must not
  // linger into the next step, which sends nothing, and the wheels are the latest step's.
  ExplorerController reused = make();
  ExplorerController fresh = make();
  ControlOutput out;
  reused.step(at(1, {0.0, 0.0}), out);
  const ControlOutput first = fresh.step(at(1, {0.0, 0.0}));
  EXPECT_EQ(out.messages.size(), 2U);
  EXPECT_EQ(out.wheels, first.wheels);
  reused.step(at(2, {0.01, 0.0}), out);
  const ControlOutput second = fresh.step(at(2, {0.01, 0.0}));
  EXPECT_TRUE(out.messages.empty());
  EXPECT_TRUE(second.messages.empty());
  EXPECT_EQ(out.wheels, second.wheels);
  EXPECT_EQ(reused.wheels(), out.wheels);
}

TEST_F(Explorer, TheDecisionPenalisesTheCellTheRobotCameFromAndPrevIsUpdatedAfterIt) {
  ExplorerController robot = make();
  EXPECT_FALSE(robot.last_choice().has_value());
  arrive_first(robot);  // goal (31, 30), prev (30, 30)
  const auto messages = sent(robot.step(at(2, {0.1, 0.0})));  // arrives at (31, 30)
  ASSERT_TRUE(robot.last_choice().has_value());
  const TargetChoice& choice = *robot.last_choice();
  // Around (31, 30), heading +x, (30, 30) is candidate 1 and still prev during the decision:
  // 0 - 1 (prev) + 0 (Free) - 0.1 (behind) - 1 (frontier distance) = -2.1. The centre (31, 30),
  // now Free, costs only its frontier distance: -1 (goal_stuck 0, not prev yet).
  EXPECT_DOUBLE_EQ(choice.scores[1], -2.1);
  EXPECT_DOUBLE_EQ(choice.scores[4], -1.0);
  EXPECT_DOUBLE_EQ(choice.scores[7], 10.1);  // (32, 30), a new frontier ahead
  EXPECT_EQ(robot.goal(), (CellIndex{32, 30}));
  EXPECT_EQ(robot.prev(), (CellIndex{31, 30}));
  ASSERT_EQ(messages.size(), 2u);
  expect_coverage(messages[0], {31, 30}, S::kFree);
  expect_position(messages[1], 2, {31, 30}, {32, 30});
}

TEST_F(Explorer, WithoutArrivalTheStuckCounterGrowsAndNothingIsSent) {
  ExplorerController robot = make();
  arrive_first(robot);
  for (std::int64_t t = 2; t <= 10; ++t) EXPECT_TRUE(robot.step(at(t, {0.03, 0.0})).messages.empty());
  EXPECT_EQ(robot.stuck(), 9);
  EXPECT_EQ(robot.goal(), (CellIndex{31, 30}));
}

TEST_F(Explorer, RangefinderHitInTheGoalMarksItOccupiedAndBacksOff) {
  ExplorerController robot = make();
  arrive_first(robot);  // goal (31, 30), prev (30, 30)
  // Tick 2, at (0.03, 0) (cell (30, 30), 3 cm from its centre). Sensor 0, direction (0.976, -0.218),
  // reads 0.03: hit estimate (0.03 + 0.02928, -0.00654) -> cell (lround(0.5928) + 30, lround(-0.0654) + 30)
  // = (31, 30), the goal. It is marked Occupied and broadcast, stuck jumps to 250, and step 4 backs
  // off to prev (the goal is already Occupied, so no second coverage message).
  Perception p = at(2, {0.03, 0.0});
  p.ranges[0] = 0.03;
  const ControlOutput out = robot.step(p);
  EXPECT_EQ(robot.map().status({31, 30}), S::kOccupied);
  EXPECT_EQ(robot.goal(), (CellIndex{30, 30}));
  EXPECT_EQ(robot.stuck(), 251);  // 250, then +1 for no arrival
  EXPECT_EQ(robot.counters().stuck_events, 1u);
  const auto messages = sent(out);
  ASSERT_EQ(messages.size(), 2u);
  expect_coverage(messages[0], {31, 30}, S::kOccupied);
  expect_position(messages[1], 2, {30, 30}, {30, 30});
  // The goal centre is straight behind: spin on the spot.
  EXPECT_EQ(std::fabs(out.wheels.left), 0.1);
  EXPECT_EQ(out.wheels.right, -out.wheels.left);

  // The same hit again: already Occupied (no message), and stuck is over 250 (no second stuck event).
  p.now = Tick(3);
  EXPECT_TRUE(robot.step(p).messages.empty());
  EXPECT_EQ(robot.stuck(), 252);
  EXPECT_EQ(robot.counters().stuck_events, 1u);
}

TEST_F(Explorer, HitInTheOwnCellSpoilsClearSoArrivalMarksNothingFree) {
  ExplorerController robot = make();
  arrive_first(robot);
  Perception back_off = at(2, {0.03, 0.0});
  back_off.ranges[0] = 0.03;
  robot.step(back_off);  // goal (30, 30), stuck 251
  // Tick 3: arrives at (0, 0) while sensor 0 reads 0.01: the estimate (0.00976, -0.00218) is in the
  // robot's own cell (30, 30), which turns Occupied. Stuck is 251 already, so no stuck event;
  // the arrival re-plans but sends no Free.
  Perception p = at(3, {0.0, 0.0});
  p.ranges[0] = 0.01;
  const auto messages = sent(robot.step(p));
  EXPECT_EQ(robot.map().status({30, 30}), S::kOccupied);
  EXPECT_EQ(robot.stuck(), 0);
  // Re-plan around (30, 30): (30, 30) itself -1 (prev) -1000 -1, (31, 30) Occupied -1000 + 0.1 - 1,
  // (30, 29) and (30, 31) 10 each, (29, 30) 9.9, (31, 29) 9.1: the first 10 wins, (30, 29).
  EXPECT_EQ(robot.goal(), (CellIndex{30, 29}));
  ASSERT_EQ(messages.size(), 2u);
  expect_coverage(messages[0], {30, 30}, S::kOccupied);
  expect_position(messages[1], 3, {30, 30}, {30, 29});
}

TEST_F(Explorer, ArrivalMarksFreeEvenOverALocalOccupied) {
  ExplorerController robot = make();
  arrive_first(robot);
  Perception p = at(2, {0.03, 0.0});
  p.ranges[0] = 0.03;
  robot.step(p);  // backing off to (30, 30)
  p = at(3, {0.03, 0.0});
  p.ranges[0] = 0.01;  // estimate (0.03976, -0.00218): (30, 30), the goal, 3 cm away: no arrival
  robot.step(p);
  ASSERT_EQ(robot.map().status({30, 30}), S::kOccupied);
  const auto messages = sent(robot.step(at(4, {0.0, 0.0})));  // arrives, nothing in sight
  // The change log holds this step's changes only.
  ASSERT_EQ(robot.map().changes().size(), 1u);
  EXPECT_EQ(robot.map().status({30, 30}), S::kFree);
  ASSERT_FALSE(messages.empty());
  expect_coverage(messages[0], {30, 30}, S::kFree);
  ASSERT_FALSE(robot.map().changes().empty());
  EXPECT_EQ(robot.map().changes().back(), (CellChange{{30, 30}, S::kOccupied, S::kFree}));
}

TEST_F(Explorer, TwoHundredAndFiftyTicksWithoutArrivalMarkTheGoalOccupiedAndFiveHundredBlacklistIt) {
  ExplorerController robot = make();
  arrive_first(robot);  // goal (31, 30), prev (30, 30); stuck 0 after tick 1
  const Vec2 parked{0.03, 0.0};
  // Ticks 2..251 each add one: stuck is 250 after tick 251, and step 4 fires at tick 252.
  for (std::int64_t t = 2; t <= 251; ++t) ASSERT_TRUE(robot.step(at(t, parked)).messages.empty()) << t;
  EXPECT_EQ(robot.stuck(), 250);
  EXPECT_EQ(robot.counters().stuck_events, 0u);
  auto messages = sent(robot.step(at(252, parked)));
  EXPECT_EQ(robot.counters().stuck_events, 1u);
  EXPECT_EQ(robot.map().status({31, 30}), S::kOccupied);
  EXPECT_EQ(robot.goal(), (CellIndex{30, 30}));  // backed off to prev
  ASSERT_EQ(messages.size(), 2u);
  expect_coverage(messages[0], {31, 30}, S::kOccupied);
  expect_position(messages[1], 252, {30, 30}, {30, 30});
  EXPECT_EQ(robot.stuck(), 251);

  // 251 after tick 252, 500 after tick 501: step 3 fires at tick 502.
  for (std::int64_t t = 253; t <= 501; ++t) ASSERT_TRUE(robot.step(at(t, parked)).messages.empty()) << t;
  EXPECT_EQ(robot.stuck(), 500);
  EXPECT_EQ(robot.counters().very_stuck_events, 0u);
  messages = sent(robot.step(at(502, parked)));
  EXPECT_EQ(robot.counters().very_stuck_events, 1u);
  EXPECT_TRUE(robot.bad_cells().contains({30, 30}));
  EXPECT_EQ(robot.map().status({30, 30}), S::kFree);  // blacklisted, not marked Occupied
  // Re-plan around the blacklisted (30, 30) from (0.03, 0): (30, 29) and (30, 31) score
  // 10 - 0.03 = 9.97 each, (29, 30) 9.87, (31, 29) 9.07, (31, 30) is Occupied: (30, 29) wins the tie.
  EXPECT_EQ(robot.goal(), (CellIndex{30, 29}));
  ASSERT_EQ(messages.size(), 1u);
  expect_position(messages[0], 502, {30, 30}, {30, 29});
  EXPECT_EQ(robot.stuck(), 252);  // set to 251, then +1

  // From then on step 3 fires every 249 ticks: 252 after tick 502, 500 after tick 750.
  for (std::int64_t t = 503; t <= 750; ++t) robot.step(at(t, parked));
  EXPECT_EQ(robot.counters().very_stuck_events, 1u);
  robot.step(at(751, parked));
  EXPECT_EQ(robot.counters().very_stuck_events, 2u);
  EXPECT_TRUE(robot.bad_cells().contains({30, 29}));
  EXPECT_EQ(robot.counters().stuck_events, 1u);
}

TEST_F(Explorer, ADwellingRobotReplansAndSendsFreeEveryTick) {
  ExplorerController robot = make();
  // Ticks 1..9, away from the goal: hear that (30, 30)'s eight neighbours are Occupied and that
  // (35, 30) is Free (frontiers 34..36 x 29..31).
  std::vector<ReceivedMessage> news;
  for (std::size_t k = 0; k < kCandidateCount; ++k)
    if (k != kGoalCandidate) news.push_back(radio(encode(CoverageMessage{candidate_cell({30, 30}, k), S::kOccupied})));
  news.push_back(radio(encode(CoverageMessage{{35, 30}, S::kFree})));
  std::int64_t t = 1;
  for (const ReceivedMessage& payload : news) {
    Perception p = at(t++, {0.5, 0.5});
    p.received = &payload;
    ASSERT_TRUE(robot.step(p).messages.empty());
  }
  EXPECT_EQ(robot.map().frontier_count(), 8);
  // Tick 10 on (30, 30)'s centre: staying costs -0 (goal_stuck) - 1 (prev = the start cell) - 4
  // (frontier distance) = -5; every neighbour is Occupied (~ -1000). The robot stays, and from then
  // on arrives again every tick: one Free message each, no position message (the goal is unchanged).
  for (int stay = 1; stay <= 20; ++stay) {
    const auto messages = sent(robot.step(at(t++, {0.0, 0.0})));
    ASSERT_EQ(messages.size(), 1u) << stay;
    expect_coverage(messages[0], {30, 30}, S::kFree);
    EXPECT_EQ(robot.goal(), (CellIndex{30, 30}));
    EXPECT_EQ(robot.goal_stuck(), stay);
  }
  EXPECT_EQ(robot.counters().decisions, 20u);
}

TEST_F(Explorer, PositionMessagesAreKeptUntilTheyExpire) {
  ExplorerController robot = make();
  const ReceivedMessage fresh = radio(encode(PositionMessage{NodeId(4), Tick(5), {10, 10}, {11, 11}}));
  const ReceivedMessage stale = radio(encode(PositionMessage{NodeId(6), Tick(4), {12, 12}, {13, 13}}));
  const ReceivedMessage newer = radio(encode(PositionMessage{NodeId(4), Tick(900), {14, 14}, {15, 15}}));
  Perception p = at(5, {0.5, 0.5});
  p.received = &fresh;  // expiry 5 >= now 5: kept
  robot.step(p);
  ASSERT_EQ(robot.known_robots().size(), 1u);
  EXPECT_EQ(robot.known_robots().entries()[0], (KnownRobot{NodeId(4), {10, 10}, {11, 11}}));
  p.received = &stale;  // expiry 4 < now 5: discarded
  robot.step(p);
  EXPECT_EQ(robot.known_robots().size(), 1u);
  EXPECT_EQ(robot.counters().late_messages, 1u);
  p.received = &newer;  // overwrites what node 4 said before
  robot.step(p);
  ASSERT_EQ(robot.known_robots().size(), 1u);
  EXPECT_EQ(robot.known_robots().entries()[0].target, (CellIndex{15, 15}));
}

TEST_F(Explorer, RemoteCoverageNeverOverwritesLocalKnowledge) {
  ExplorerController robot = make();
  arrive_first(robot);  // (30, 30) Free locally
  const ReceivedMessage occupied_here = radio(encode(CoverageMessage{{30, 30}, S::kOccupied}));
  const ReceivedMessage occupied_frontier = radio(encode(CoverageMessage{{31, 31}, S::kOccupied}));
  Perception p = at(2, {0.03, 0.0});
  p.received = &occupied_here;
  robot.step(p);
  EXPECT_EQ(robot.map().status({30, 30}), S::kFree);
  p.received = &occupied_frontier;
  robot.step(p);
  EXPECT_EQ(robot.map().status({31, 31}), S::kOccupied);
}

TEST_F(Explorer, AGarbledPayloadIsAnError) {
  ExplorerController robot = make();
  Payload garbage;
  garbage.bytes[0] = 42;
  garbage.size = 3;
  Perception p = at(1, {0.5, 0.5});
  const ReceivedMessage garbled = radio(garbage);
  p.received = &garbled;
  EXPECT_THROW(robot.step(p), Error);
}

TEST_F(Explorer, MessagesAreReceivedAfterTheDecisionOfTheSameTick) {
  ExplorerController robot = make();
  // Node 5 announces (31, 30), the cell robot 0 is about to pick; the decision comes first.
  const ReceivedMessage news = radio(encode(PositionMessage{NodeId(5), Tick(1000), {32, 30}, {31, 30}}));
  Perception p = at(1, {0.0, 0.0});
  p.received = &news;
  robot.step(p);
  EXPECT_EQ(robot.goal(), (CellIndex{31, 30}));
  EXPECT_NE(robot.known_robots().find(NodeId(5)), nullptr);
}

TEST_F(Explorer, FirstDecisionWithoutAnyFrontierPicksCandidateZero) {
  ExplorerController robot = make();
  // At (0, 0) sensor 0 reads 0.01: the estimate (0.00976, -0.00218) is in (30, 30), the robot's
  // own cell and its goal. It turns Occupied, clear is spoilt and stuck jumps to 250; step 4 cannot
  // back off (goal = prev) and re-plans on a map without frontiers: all nine scores are -DBL_MAX,
  // so candidate 0, (29, 29), wins. The arrival test then fails (the new goal is 14 cm away).
  Perception p = at(1, {0.0, 0.0});
  p.ranges[0] = 0.01;
  const auto messages = sent(robot.step(p));
  EXPECT_EQ(robot.goal(), (CellIndex{29, 29}));
  EXPECT_EQ(robot.counters().stuck_events, 1u);
  ASSERT_EQ(messages.size(), 2u);
  expect_coverage(messages[0], {30, 30}, S::kOccupied);
  expect_position(messages[1], 1, {30, 30}, {29, 29});
}

TEST_F(Explorer, NanCentroidSendsTheRobotOnABlindDiagonalMove) {
  ExplorerController robot = make(ConstantCohesion{});
  arrive_first(robot);
  EXPECT_EQ(robot.goal(), (CellIndex{29, 29}));  // candidate 0, not (31, 30)
}

TEST_F(Explorer, AnOffGridWinnerLeavesTheGoalWhereItIs) {
  // Start on the edge cell (0, 30) at (-3, 0). With constant cohesion and nobody known, candidate 0
  // (-1, 29) wins and is off the grid: the robot keeps (0, 30) and only reports the Free cell.
  ExplorerController robot = make(ConstantCohesion{}, {-3.0, 0.0});
  const auto messages = sent(robot.step(at(1, {-3.0, 0.0})));
  EXPECT_EQ(robot.goal(), (CellIndex{0, 30}));
  EXPECT_EQ(robot.goal_stuck(), 0);  // the pick was index 0, not 4
  ASSERT_EQ(messages.size(), 1u);
  expect_coverage(messages[0], {0, 30}, S::kFree);
}

TEST_F(Explorer, MixedCohesionAppliesExactlyWhileTheLastHiIsUnder300TicksOld) {
  // Observable through the NaN centroid: with cohesion on (and nobody known) the first decision
  // picks (29, 29); with it off, (31, 30).
  const auto first_goal = [&](std::int64_t hi_tick, std::int64_t decision_tick, Criticality at_decision) {
    ExplorerController robot = make(MixedCriticalityCohesion{});
    if (hi_tick > 0) {
      Perception p = at(hi_tick, {0.5, 0.5});
      p.criticality = Criticality::kHi;
      robot.step(p);
      EXPECT_EQ(robot.last_hi(), Tick(hi_tick));
    }
    Perception p = at(decision_tick, {0.0, 0.0});
    p.criticality = at_decision;
    robot.step(p);
    return robot.goal();
  };
  const CellIndex on{29, 29};
  const CellIndex off{31, 30};
  EXPECT_EQ(first_goal(0, 5, Criticality::kLo), off);       // never HI
  EXPECT_EQ(first_goal(0, 5, Criticality::kHi), on);        // HI in the deciding tick: age 0
  EXPECT_EQ(first_goal(1, 300, Criticality::kLo), on);      // age 299
  EXPECT_EQ(first_goal(1, 301, Criticality::kLo), off);     // age 300
  EXPECT_EQ(first_goal(1000, 1299, Criticality::kLo), on);  // age 299
  EXPECT_EQ(first_goal(1000, 1300, Criticality::kLo), off); // age 300
}

TEST_F(Explorer, HitEstimateUsesTheRayFromTheBodyCentreAndTheStrictThreshold) {
  // Heading +y: sensor 2 (direction (0, -1), the right side) points along +x. Robot at (0.06, 0),
  // cell (31, 30), goal still (30, 30) and 6 cm away.
  ExplorerController robot = make();
  Perception p = at(1, {0.06, 0.0}, std::numbers::pi / 2);
  p.ranges[2] = 0.09;  // not below 0.09: no obstacle
  EXPECT_TRUE(robot.step(p).messages.empty());
  // 0.0899: estimate 0.06 + 0.0899 = 0.1499 -> cell 31, the robot's own cell. Counting the 3.5 cm
  // sensor offset would give 0.1849 -> cell 32; the reference leaves it out.
  p.now = Tick(2);
  p.ranges[2] = 0.0899;
  const auto messages = sent(robot.step(p));
  ASSERT_EQ(messages.size(), 1u);
  expect_coverage(messages[0], {31, 30}, S::kOccupied);
  EXPECT_EQ(robot.map().status({32, 30}), S::kUnknown);
}

TEST_F(Explorer, UpToEightOccupiedCellsFromOneScan) {
  ExplorerController robot = make();
  Perception p = at(1, {0.5, 0.5});  // cell (35, 35); the goal (30, 30) is far away
  p.ranges.fill(0.08);
  const auto messages = sent(robot.step(p));
  // Each estimate is 8 cm from the centre along its sensor's direction; count distinct cells.
  std::vector<CellIndex> cells;
  for (const auto& mount : spec.rangefinders) {
    const CellIndex c = kPaperGrid.cell_of(Vec2{0.5, 0.5} + 0.08 * mount.direction);
    if (std::find(cells.begin(), cells.end(), c) == cells.end()) cells.push_back(c);
  }
  ASSERT_EQ(messages.size(), cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) expect_coverage(messages[i], cells[i], S::kOccupied);
}

// --- steering (section 4.6); the goal is (30, 30), centre (0, 0), and the robot is elsewhere

WheelCommand wheels_at(ExplorerController& robot, Vec2 position, double yaw) {
  return robot.step(at(1, position, yaw)).wheels;
}

TEST_F(Explorer, SteeringStraightAheadIsFullSpeed) {
  ExplorerController robot = make();
  EXPECT_EQ(wheels_at(robot, {-0.1, 0.0}, 0.0), (WheelCommand{0.1, 0.1}));
}

TEST_F(Explorer, SteeringSpinsWhileTheHeadingErrorIsLarge) {
  ExplorerController robot = make();
  // Goal to the left (at +90 degrees): e = 0 - pi/2, turn = -pi/2 * 2.825 < -0.1: spin left.
  EXPECT_EQ(wheels_at(robot, {0.0, -0.1}, 0.0), (WheelCommand{-0.1, 0.1}));
  // Goal to the right: spin right.
  EXPECT_EQ(wheels_at(robot, {0.0, 0.1}, 0.0), (WheelCommand{0.1, -0.1}));
}

TEST_F(Explorer, SteeringCorrectsASmallHeadingError) {
  ExplorerController robot = make();
  // Heading -0.02 rad, goal straight along +x: e = -0.02, turn = -0.02 * 0.5 * 0.0565 / 0.01 =
  // -0.0565, linear = min(forward ~ 10, 0.1 - 0.0565) = 0.0435: left 0.0435 - 0.0565, right 0.1.
  const WheelCommand w = wheels_at(robot, {-0.1, 0.0}, -0.02);
  EXPECT_NEAR(w.left, -0.013, 1e-12);
  EXPECT_NEAR(w.right, 0.1, 1e-12);
  EXPECT_LE(w.right, 0.1);
}

TEST_F(Explorer, SteeringCreepsWhenTheGoalIsWithinACentimetre) {
  // Normally the arrival test fires within 1 cm; shrink its radius to see the forward request.
  settings.arrival_radius = 0.0001;
  ExplorerController robot = make();
  // 5 mm short: forward = cos(0) * 0.005 / 0.01 = 0.5, capped at 0.1 - |turn| = 0.1.
  EXPECT_EQ(wheels_at(robot, {-0.005, 0.0}, 0.0), (WheelCommand{0.1, 0.1}));
  // 0.5 mm short: forward = 0.0005 / 0.01 = 0.05.
  const WheelCommand w = wheels_at(robot, {-0.0005, 0.0}, 0.0);
  EXPECT_NEAR(w.left, 0.05, 1e-12);
  EXPECT_EQ(w.left, w.right);
}

TEST_F(Explorer, SteeringNeverDrivesBackwards) {
  ExplorerController robot = make();
  // Goal 100 degrees off: |e| > pi/2, so forward is 0; turn = 1.745 * 2.825 > 0.1: a pure spin.
  const double yaw = std::numbers::pi - degrees_to_radians(80.0);
  const WheelCommand w = wheels_at(robot, {-0.1, 0.0}, yaw);
  EXPECT_EQ(w.left + w.right, 0.0);
}

}  // namespace
}  // namespace mcswarm
