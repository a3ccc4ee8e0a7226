// Tests of experiment/radio_experiment: layouts, the positions file, traffic specs, exact numbers
// for a loss-free run, laws of lossy runs (determinism, HI grows with distance), the outputs, and
// the set-up from the experiment config (radio_experiment_config) with its located errors.
#include "mcswarm/experiment/radio_experiment.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "mcswarm/core/error.hpp"
#include "mcswarm/experiment/config.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(Layouts, LineAndCircle) {
  const auto line = line_layout(4, 0.5);
  ASSERT_EQ(line.size(), 4u);
  EXPECT_EQ(line[0], (Vec2{0.0, 0.0}));
  EXPECT_EQ(line[3], (Vec2{1.5, 0.0}));
  const auto circle = circle_layout(4, 2.0);
  ASSERT_EQ(circle.size(), 4u);
  EXPECT_NEAR(circle[0].x, 2.0, 1e-15);
  EXPECT_NEAR(circle[1].y, 2.0, 1e-15);  // node 1 at 90 degrees
  EXPECT_NEAR(circle[2].x, -2.0, 1e-15);
  for (const Vec2 p : circle) EXPECT_NEAR(norm(p), 2.0, 1e-15);
}

TEST(Layouts, GridFillsRowsOfCeilSqrtN) {
  const auto grid = grid_layout(10, 0.5);  // 4 columns: rows of 4, 4 and 2
  ASSERT_EQ(grid.size(), 10u);
  EXPECT_EQ(grid[3], (Vec2{1.5, 0.0}));
  EXPECT_EQ(grid[4], (Vec2{0.0, 0.5}));
  EXPECT_EQ(grid[9], (Vec2{0.5, 1.0}));
  const auto square = grid_layout(9, 1.0);  // 3 x 3
  EXPECT_EQ(square[8], (Vec2{2.0, 2.0}));
}

class PositionsFile : public ::testing::Test {
 protected:
  std::filesystem::path path = std::filesystem::temp_directory_path() / "mcswarm_radio_positions_test.csv";
  void write(const std::string& text) { std::ofstream(path) << text; }
  void TearDown() override { std::filesystem::remove(path); }
};

TEST_F(PositionsFile, ReadsXyLinesSkippingHeaderCommentsAndBlanks) {
  write("x,y\n# two nodes\n0.5, -1\n\n  2e-1,3 \n");
  const auto positions = read_positions_csv(path);
  ASSERT_EQ(positions.size(), 2u);
  EXPECT_EQ(positions[0], (Vec2{0.5, -1.0}));
  EXPECT_EQ(positions[1], (Vec2{0.2, 3.0}));
}

TEST_F(PositionsFile, ErrorsNameTheFileAndLine) {
  write("0,0\n1;2\n");
  EXPECT_THAT(error_of([&] { (void)read_positions_csv(path); }),
              HasSubstr(path.string() + ":2: expected two numbers 'x,y' in metres, got '1;2'"));
  write("0,0\n1,abc\n");
  EXPECT_THAT(error_of([&] { (void)read_positions_csv(path); }), HasSubstr(":2:"));
  write("# nothing\n");
  EXPECT_THAT(error_of([&] { (void)read_positions_csv(path); }), HasSubstr("no positions"));
  EXPECT_THAT(error_of([&] { (void)read_positions_csv(path.string() + ".missing"); }), HasSubstr("cannot open"));
}

TEST(TrafficBuffer, ParsesTheFiveFields) {
  const TrafficBuffer a = parse_traffic_buffer("position:hi:80:9:100", 10);
  EXPECT_EQ(a.settings.name, "position");
  EXPECT_EQ(a.settings.criticality, Criticality::kHi);
  EXPECT_EQ(a.settings.ttl, Ticks(80));
  EXPECT_EQ(a.settings.target_acks, 9u);
  EXPECT_EQ(a.period, Ticks(100));
  const TrafficBuffer b = parse_traffic_buffer("chat:lo:never:all:7", 5);
  EXPECT_EQ(b.settings.criticality, Criticality::kLo);
  EXPECT_FALSE(b.settings.ttl.has_value());
  EXPECT_EQ(b.settings.target_acks, 4u);  // all = 5 - 1 peers
  EXPECT_EQ(b.period, Ticks(7));
}

TEST(TrafficBuffer, ErrorsQuoteTheSpec) {
  const auto error = [](std::string_view spec) { return error_of([&] { (void)parse_traffic_buffer(spec, 10); }); };
  EXPECT_THAT(error("a:hi:80:9"), HasSubstr("--buffer 'a:hi:80:9': expected NAME:CRIT:TTL:ACKS:PERIOD (5 fields), got 4"));
  EXPECT_THAT(error(":hi:80:9:100"), HasSubstr("the name is empty"));
  EXPECT_THAT(error("a:mid:80:9:100"), HasSubstr("criticality must be lo or hi, not 'mid'"));
  EXPECT_THAT(error("a:hi:soon:9:100"), HasSubstr("TTL must be a number of ticks >= 0 or 'never'"));
  EXPECT_THAT(error("a:hi:80:0:100"), HasSubstr("ACKS must be a number >= 1 or 'all'"));
  EXPECT_THAT(error("a:hi:80:10:100"), HasSubstr("ACKS 10 is more than the 9 other nodes could give"));
  EXPECT_THAT(error("a:hi:80:9:0"), HasSubstr("PERIOD must be a number of ticks >= 1"));
}

RadioExperimentConfig paper_line(double spacing, LinkModel link) {
  RadioExperimentConfig config;
  config.positions = line_layout(10, spacing);
  config.link = link;
  return config;
}

TEST(RadioExperiment, LossFreeRunGivesTheExactLatencies) {
  // Perfect links, 10 nodes, the paper's buffers, period 100 each, 60 s. Node i queues both
  // buffers at q = 1 + 10 i + 100 m (sense phase). Its own slots are t = i + 1 (mod 10), so:
  //   position: sent at q + i (node 0: q + 10), confirmed one round later: latency i + 10 (node 0: 20);
  //   coverage: waits for position, sent at the slot position is confirmed in: latency i + 20 (node 0: 30).
  // At the end (t = 6000): node 9's last position (q = 5991) would be confirmed at 6010, too late;
  // coverage of nodes 8 and 9 likewise (5981 + 28 = 6009, 5991 + 29 = 6020): pending 1 and 2.
  // Position latencies are 11..20, 60 of each but 59 of 19 (node 9): 599 values, the median is the
  // 300th (rank 0.5 * 598 = 299, 0-based), which is the last of the five blocks 11..15: 15.
  // Coverage: 21..30, 59 of 28 and of 29: 598 values, rank 298.5, between two 25s: 25.
  const RadioExperimentReport report = run_radio_experiment(paper_line(0.5, PerfectLink{}));
  ASSERT_EQ(report.buffers.size(), 2u);
  const BufferReport& position = report.buffers[0];
  const BufferReport& coverage = report.buffers[1];
  EXPECT_EQ(position.name, "position");
  EXPECT_EQ(position.counters.queued, 600u);
  EXPECT_EQ(position.counters.confirmed, 599u);
  EXPECT_EQ(position.pending, 1u);
  EXPECT_EQ(position.counters.expired, 0u);
  EXPECT_DOUBLE_EQ(position.delivery_ratio(), 599.0 / 600.0);
  EXPECT_EQ(position.confirmation_latency.count, 599u);
  EXPECT_EQ(position.confirmation_latency.median, 15.0);
  EXPECT_EQ(position.confirmation_latency.max, 20.0);
  EXPECT_EQ(coverage.counters.confirmed, 598u);
  EXPECT_EQ(coverage.pending, 2u);
  EXPECT_EQ(coverage.confirmation_latency.median, 25.0);
  EXPECT_EQ(coverage.confirmation_latency.max, 30.0);
  // Receivers hear a message in the tick it is sent: i ticks after queueing (node 0: 10); node 9's
  // last coverage message (due at 6010) is never sent.
  EXPECT_EQ(position.received_by_all, 600u);
  EXPECT_EQ(position.reception_latency.median, 5.5);
  EXPECT_EQ(coverage.received_by_all, 599u);
  EXPECT_EQ(report.hi_fraction, 0.0);
  EXPECT_EQ(report.switches_to_hi, 0u);
  // Frames: every own slot sends one: 6000 ticks / 10 slots x 10 nodes.
  EXPECT_EQ(report.totals.payload_frames_sent + report.totals.noop_frames_sent, 6000u);
  EXPECT_EQ(report.totals.retransmissions, 0u);
  // Every message is in the report, with the latencies above.
  ASSERT_EQ(report.messages.size(), 1200u);
  std::size_t confirmed = 0;
  for (const RadioMessage& m : report.messages) {
    if (!m.confirmed) continue;
    ++confirmed;
    const std::int64_t wait = m.sender == 0 ? 10 : m.sender;
    EXPECT_EQ((*m.confirmed - m.queued).count(), wait + (m.buffer == 0 ? 10 : 20));
  }
  EXPECT_EQ(confirmed, 599u + 598u);
}

TEST(RadioExperiment, SameSeedSameReportOtherSeedAnother) {
  const RadioExperimentConfig config = paper_line(0.5, PaperLinkModel::with_k(0.5));
  const std::string a = format_radio_report(run_radio_experiment(config));
  EXPECT_EQ(a, format_radio_report(run_radio_experiment(config)));
  RadioExperimentConfig other = config;
  other.seed = 2;
  EXPECT_NE(a, format_radio_report(run_radio_experiment(other)));
}

TEST(RadioExperiment, LawHiTimeGrowsAndDeliveryFallsAsTheLineStretches) {
  // k = 1/2: on a circle of radius 0.2 m every link is shorter than d0 = 0.5 m and at 0.95 (LO is
  // stable, section 3.6); at 0.5 m spacing the line spans 4.5 m, where the end-to-end PDR is
  // 0.95 / (1 + 8^2) = 0.0146.
  RadioExperimentConfig huddle = paper_line(0.5, PaperLinkModel::with_k(0.5));
  huddle.positions = circle_layout(10, 0.2);
  const RadioExperimentReport tight = run_radio_experiment(huddle);
  const RadioExperimentReport wide = run_radio_experiment(paper_line(0.5, PaperLinkModel::with_k(0.5)));
  EXPECT_LT(tight.hi_fraction, 0.05);
  EXPECT_GT(wide.hi_fraction, 0.3);
  EXPECT_GT(tight.buffers[0].delivery_ratio(), wide.buffers[0].delivery_ratio());
  EXPECT_GT(wide.buffers[0].counters.expired, tight.buffers[0].counters.expired);
  // The end nodes of the wide line are the ones in HI.
  EXPECT_GT(wide.nodes.front().hi_fraction, wide.nodes[5].hi_fraction);
  EXPECT_GT(wide.nodes.back().hi_fraction, wide.nodes[5].hi_fraction);
}

// The paper's two buffers on a 10-node line at 0.5 m spacing for 300 s, as `mcswarm radio --csv`
// wrote them when the experiment still had its own tick loop (mcswarm 0.1.0 at commit 0abdc5c).
// Running the protocol through the simulation's tick instead must not change a digit.
TEST(RadioExperiment, TheSimulationsTickGivesTheResultsOfTheFormerOwnLoop) {
  const auto csv_of = [](double k) {
    RadioExperimentConfig config = paper_line(0.5, PaperLinkModel::with_k(k));
    config.duration = seconds_to_ticks(300);
    std::ostringstream out;
    write_radio_report_csv(run_radio_experiment(config), out);
    return out.str();
  };
  EXPECT_EQ(csv_of(0.25), std::string(
      "buffer,criticality,ttl_ticks,target_acks,period_ticks,queued,refused,confirmed,delivery_ratio,latency_median_ticks,latency_p95_ticks,latency_max_ticks,expired,flushed,pending,received_by_all,received_by_all_ratio,reception_latency_median_ticks,reception_latency_p95_ticks,reception_latency_max_ticks,hi_fraction,switches_to_hi,switches_to_lo,nodes,duration_ticks,seed\n"
      "position,hi,80,9,100,3000,0,2798,0.9326666666666666,36,78,117,199,0,3,2988,0.996,17,40,98,0.3783066666666667,135,131,10,30000,1\n"
      "coverage,hi,never,9,100,3000,0,2804,0.9346666666666666,78,5589,10089,0,0,196,2808,0.936,56,5575.500000000001,9999,0.3783066666666667,135,131,10,30000,1\n"));
  EXPECT_EQ(csv_of(1.0), std::string(
      "buffer,criticality,ttl_ticks,target_acks,period_ticks,queued,refused,confirmed,delivery_ratio,latency_median_ticks,latency_p95_ticks,latency_max_ticks,expired,flushed,pending,received_by_all,received_by_all_ratio,reception_latency_median_ticks,reception_latency_p95_ticks,reception_latency_max_ticks,hi_fraction,switches_to_hi,switches_to_lo,nodes,duration_ticks,seed\n"
      "position,hi,80,9,100,3000,0,34,0.011333333333333334,75.5,85,85,2958,0,8,981,0.327,52,75,110,0.99465,10,0,10,30000,1\n"
      "coverage,hi,never,9,100,3000,0,65,0.021666666666666667,13095,27275.2,29291,0,0,2935,74,0.024666666666666667,11690,27331.199999999997,28485,0.99465,10,0,10,30000,1\n"));
}

TEST(RadioExperiment, NodesCloserThanTwoBodyRadiiAreRefused) {
  RadioExperimentConfig config = paper_line(0.5, PerfectLink{});
  config.positions = line_layout(4, 0.07);
  EXPECT_THAT(error_of([&] { (void)run_radio_experiment(config); }),
              HasSubstr("nodes 0 and 1 are 0.07 m apart: every node is a Pi-Puck body and needs at least 0.0724 m"));
}

TEST(RadioExperiment, NaiveBroadcastDeliversWithoutConfirming) {
  // Perfect links: one node talks per tick (listen before talk), every frame reaches everyone.
  RadioExperimentConfig config = paper_line(0.5, PerfectLink{});
  config.mac = NaiveBroadcastSettings{.repeats = 1};
  const RadioExperimentReport report = run_radio_experiment(config);
  EXPECT_FALSE(report.confirms);
  EXPECT_EQ(report.mac_name, "naive-broadcast");
  EXPECT_EQ(report.buffers[0].counters.confirmed, 0u);
  EXPECT_EQ(report.buffers[0].received_by_all, 600u);
  EXPECT_EQ(report.collisions, 0u);
  EXPECT_EQ(report.totals.payload_frames_sent, 2 * 1200u);  // 1200 messages x 2 copies
  EXPECT_EQ(report.totals.retransmissions, 1200u);
  for (const NodeReport& node : report.nodes) EXPECT_DOUBLE_EQ(node.received_fraction, 1.0);
}

TEST(RadioExperiment, LoTrafficIsRefusedInHi) {
  RadioExperimentConfig config = paper_line(0.6, PaperLinkModel::with_k(1.0));
  MixedCriticalitySettings mac;
  mac.buffers = {parse_traffic_buffer("alarm:hi:80:all:100", 10).settings,
                 parse_traffic_buffer("chatter:lo:never:all:50", 10).settings};
  config.mac = mac;
  config.periods = {Ticks(100), Ticks(50)};
  const RadioExperimentReport report = run_radio_experiment(config);
  EXPECT_GT(report.buffers[1].counters.refused, 0u);
  EXPECT_GT(report.buffers[1].counters.flushed, 0u);
  EXPECT_EQ(report.buffers[0].counters.refused, 0u);
  const BufferCounters& c = report.buffers[1].counters;
  EXPECT_EQ(c.queued, c.confirmed + c.expired + c.flushed + report.buffers[1].pending);
}

TEST(RadioExperiment, ValidateNamesWhatIsWrong) {
  RadioExperimentConfig config = paper_line(0.5, PerfectLink{});
  config.periods = {Ticks(100)};
  EXPECT_THAT(error_of([&] { config.validate(); }), HasSubstr("1 periods for 2 MAC buffers"));
  config.periods = {Ticks(100), Ticks(0)};
  EXPECT_THAT(error_of([&] { config.validate(); }), HasSubstr("buffer 1 has period 0 ticks"));
  config = paper_line(0.5, PerfectLink{});
  config.positions.resize(1);
  EXPECT_THAT(error_of([&] { config.validate(); }), HasSubstr("2..1024 nodes, not 1"));
  config = paper_line(0.5, PerfectLink{});
  config.positions.resize(5);  // the paper's 9 acks cannot come from 4 peers
  EXPECT_THAT(error_of([&] { config.validate(); }), HasSubstr("radio.mac.buffers[0].target_acks must be <= 4"));
}

TEST(RadioExperiment, CsvHasOneRowPerBufferAndAsManyFieldsAsTheHeader) {
  for (const MacSettings& mac : {MacSettings{MixedCriticalitySettings{}}, MacSettings{NaiveBroadcastSettings{}}}) {
    RadioExperimentConfig config = paper_line(0.5, PaperLinkModel::with_k(0.5));
    config.mac = mac;
    config.duration = seconds_to_ticks(5);
    std::ostringstream out;
    write_radio_report_csv(run_radio_experiment(config), out);
    std::istringstream in(out.str());
    std::string header, row;
    std::getline(in, header);
    EXPECT_THAT(header, HasSubstr("buffer,criticality,ttl_ticks"));
    const auto fields = [](const std::string& line) { return std::count(line.begin(), line.end(), ',') + 1; };
    int rows = 0;
    while (std::getline(in, row)) {
      EXPECT_EQ(fields(row), fields(header)) << row;
      ++rows;
    }
    EXPECT_EQ(rows, 2);
  }
}

// ------------------------------------------------------------------------- from the experiment config

ConfigSource builtin_with(std::vector<Override> overrides) {
  ConfigSource source = builtin_config_source();
  source.overrides = std::move(overrides);
  return source;
}

TEST(RadioExperimentConfig, TheBuiltInConfigIsThePapersLineAndBuffers) {
  const RadioExperimentConfig config = parse_radio_experiment_config(builtin_config_source());
  EXPECT_EQ(config.positions, line_layout(10, 0.5));
  EXPECT_EQ(describe_link(config.link), describe_link(PaperLinkModel::with_k(0.25)));
  const auto* mac = std::get_if<MixedCriticalitySettings>(&config.mac);
  ASSERT_NE(mac, nullptr);
  ASSERT_EQ(mac->buffers.size(), 2u);
  EXPECT_EQ(mac->buffers[0].name, "position");
  EXPECT_EQ(mac->buffers[0].target_acks, 9u);
  EXPECT_EQ(config.periods, (std::vector<Ticks>{Ticks(100), Ticks(100)}));
  EXPECT_EQ(config.duration, seconds_to_ticks(1200));
  EXPECT_EQ(config.seed, 1u);
}

TEST(RadioExperimentConfig, LayoutsPeriodsAndPositionsFileFromKeys) {
  const RadioExperimentConfig grid = parse_radio_experiment_config(builtin_with(
      {{"radio_experiment.layout", "\"grid\""}, {"radio_experiment.spacing", "0.3"}, {"arena.robot_count", "9"},
       {"radio.mac.buffers", "[{name = \"a\", target_acks = 8}, {name = \"b\"}]"},
       {"radio_experiment.period_ticks", "[7, 300]"}}));
  EXPECT_EQ(grid.positions, grid_layout(9, 0.3));
  EXPECT_EQ(grid.periods, (std::vector<Ticks>{Ticks(7), Ticks(300)}));
  const RadioExperimentConfig circle =
      parse_radio_experiment_config(builtin_with({{"radio_experiment.layout", "\"circle\""}, {"radio_experiment.radius", "2"}}));
  EXPECT_EQ(circle.positions, circle_layout(10, 2.0));

  const auto path = std::filesystem::temp_directory_path() / "mcswarm_radio_config_positions.csv";
  std::ofstream(path) << "0,0\n0.3,0\n0,0.4\n";
  const auto from_file = [&](std::string_view robots) {
    return parse_radio_experiment_config(builtin_with({{"radio_experiment.layout", "\"file\""},
                                                       {"radio_experiment.positions_file", toml_literal(SweepValue{path.string()})},
                                                       {"arena.robot_count", std::string(robots), "--nodes 4"},
                                                       {"radio.mac.buffers", "[{name = \"a\", target_acks = 2}]"}}));
  };
  EXPECT_EQ(from_file("3").positions, (std::vector<Vec2>{{0, 0}, {0.3, 0}, {0, 0.4}}));
  EXPECT_THAT(error_of([&] { (void)from_file("4"); }),
              HasSubstr("--nodes 4: radio_experiment.positions_file '" + path.string() +
                        "' has 3 positions, but arena.robot_count is 4"));
  std::filesystem::remove(path);
  EXPECT_THAT(error_of([&] { (void)from_file("3"); }),
              HasSubstr("radio_experiment.positions_file: " + path.string() + ": cannot open the positions file"));
}

TEST(RadioExperimentConfig, ErrorsNameTheKeysAndWhereTheyWereSet) {
  const auto error = [](ConfigSource source) { return error_of([&] { (void)parse_radio_experiment_config(source); }); };
  EXPECT_THAT(error(builtin_with({{"radio_experiment.period_ticks", "[100, 100, 100]", "--set period"}})),
              HasSubstr("--set period: radio_experiment.period_ticks gives 3 periods for the 2 buffers"));
  EXPECT_THAT(error(builtin_with({{"radio.link.model", "\"obstacle\"", "--link obstacle"}})),
              HasSubstr("--link obstacle: radio.link.model = \"obstacle\" has nothing to attenuate"));
  EXPECT_THAT(error(builtin_with({{"radio_experiment.layout", "\"file\""}})),
              HasSubstr("radio_experiment.layout = \"file\" needs radio_experiment.positions_file"));
  EXPECT_THAT(error({"[radio_experiment]\nspacing = 0.05\n", "mine.toml", {}}),
              HasSubstr("nodes 0 and 1 are 0.05 m apart"));
  EXPECT_THAT(error({"[radio_experiment]\nspacing = -1\n", "mine.toml", {}}),
              HasSubstr("mine.toml:2: radio_experiment.spacing: -1 is out of range"));
  // The exploration's runs do not read the table, so no sweep varies it.
  EXPECT_THAT(error_of([] {
                (void)parse_config({"[[sweep.axes]]\nkey = \"radio_experiment.spacing\"\nvalues = [0.5, 1.0]\n", "s.toml", {}});
              }),
              HasSubstr("s.toml:2: sweep.axes[0].key: 'radio_experiment.spacing' is a key of mcswarm radio"));
}

TEST(RadioExperimentConfig, ARunsIdentityDoesNotDependOnTheRadioExperiment) {
  EXPECT_EQ(effective_config_text(builtin_with({{"radio_experiment.spacing", "2"}}), {}),
            effective_config_text(builtin_config_source(), {}));
}

TEST(RadioExperiment, AirTightConfirmsAMessageWhenEveryCopyIsConfirmed) {
  // Perfect links: every unicast copy is acknowledged, so every message that left its buffer was
  // confirmed by all 9 copies; the counters count copies, the messages and receptions messages.
  RadioExperimentConfig config = parse_radio_experiment_config(builtin_with(
      {{"radio.link.model", "\"perfect\""}, {"radio.mac.protocol", "\"airtight\""},
       {"radio_experiment.period_ticks", "[300, 300]"}, {"experiment.duration_s", "60"}}));
  const RadioExperimentReport report = run_radio_experiment(config);
  EXPECT_TRUE(report.confirms);
  EXPECT_TRUE(report.counts_copies);
  ASSERT_EQ(report.buffers.size(), 2u);
  for (const BufferReport& b : report.buffers) {
    EXPECT_EQ(b.messages, 10u * 20u) << b.name;  // 10 nodes, one message per 300 ticks for 6000 ticks
    EXPECT_EQ(b.counters.queued, 9 * b.messages) << b.name;
    EXPECT_EQ(b.counters.expired, 0u) << b.name;
    EXPECT_EQ(b.counters.queued, b.counters.confirmed + b.pending) << b.name;
    // Only the last message of each node can still be on its way at the end.
    EXPECT_LE(b.received_by_all, b.messages) << b.name;
    EXPECT_GE(b.received_by_all + 10, b.messages) << b.name;
    EXPECT_DOUBLE_EQ(b.received_by_all_ratio(), static_cast<double>(b.received_by_all) / static_cast<double>(b.messages));
  }
  std::size_t confirmed = 0;
  for (const RadioMessage& m : report.messages) confirmed += m.confirmed ? 1 : 0;
  const std::uint64_t copies_confirmed = report.buffers[0].counters.confirmed + report.buffers[1].counters.confirmed;
  // Every message whose 9 copies were confirmed, and none with a copy still pending.
  EXPECT_LE(9 * confirmed, copies_confirmed);
  EXPECT_GT(9 * confirmed + 9 * 2 * 10, copies_confirmed);
  EXPECT_EQ(report.buffers[0].confirmation_latency.count + report.buffers[1].confirmation_latency.count, confirmed);
}

TEST(RadioExperiment, ReportTableShowsEveryBufferAndNode) {
  const RadioExperimentReport report = run_radio_experiment(paper_line(0.5, PerfectLink{}));
  const std::string table = format_radio_report(report);
  EXPECT_THAT(table, HasSubstr("10 nodes, link perfect, MAC mixed-criticality, 60 s (6000 ticks), seed 1"));
  // p95: rank 0.95 * 598 = 568.1, inside the last block (the 20s at 539..598).
  EXPECT_THAT(table, HasSubstr("15 / 20 / 20  (150 ms)"));
  EXPECT_THAT(table, HasSubstr("HI fraction 0.0000"));
  EXPECT_THAT(table, HasSubstr("coverage"));
  EXPECT_EQ(describe_link(PaperLinkModel::with_k(0.5)), "paper (pdr_max 0.95, d0 0.5 m, k 0.5 /m = 1/dropoff_factor 2 m)");
}

}  // namespace
}  // namespace mcswarm
