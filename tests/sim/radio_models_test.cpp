// The exploration run with every link model and every MAC protocol of the radio module: the
// explorer's traffic goes through each (its buffers are found by name), runs keep the usual
// invariants, and the per-second series are the same bytes whether runs execute on one thread or
// side by side on three.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "mcswarm/sim/metrics.hpp"
#include "mcswarm/sim/simulation.hpp"

namespace mcswarm {
namespace {

struct RadioCase {
  std::string name;
  LinkModel link;
  MacSettings mac;
};

std::vector<RadioCase> cases() {
  const MacSettings paper_mac = MixedCriticalitySettings{};
  std::vector<RadioCase> all{
      {"log-distance", LogDistanceLink{}, paper_mac},
      {"obstacle", ObstacleLink{}, paper_mac},
      {"gilbert-elliott", GilbertElliottLink{}, paper_mac},
      {"trace", MeasuredTraceLink{.source = "", .points = {{0.5, 0.95}, {3.0, 0.7}, {6.0, 0.2}, {8.5, 0.0}}}, paper_mac},
      {"airtight", PaperLinkModel::with_k(0.25), AirTightSettings{}},
      {"flooding", PaperLinkModel::with_k(0.25), FloodingSettings{}},
      {"airtight over obstacles", ObstacleLink{}, AirTightSettings{}},
      {"flooding over bursts", GilbertElliottLink{}, FloodingSettings{}},
  };
  return all;
}

std::vector<SecondSample> run(const RadioCase& c) {
  SimulationSettings settings;
  settings.seed = 3;
  settings.duration = seconds_to_ticks(60);
  settings.link = c.link;
  settings.mac = c.mac;
  Simulation simulation(settings);
  simulation.run();
  return simulation.series();
}

std::string bytes_of(const std::vector<SecondSample>& series) {
  std::string text;
  for (const SecondSample& s : series) text += metric_csv_fields(s) + "\n";
  return text;
}

TEST(RadioModels, TheExplorerRunsWithEveryLinkModelAndProtocol) {
  for (const RadioCase& c : cases()) {
    const std::vector<SecondSample> series = run(c);
    ASSERT_EQ(series.size(), 60u) << c.name;
    for (std::size_t i = 1; i < series.size(); ++i) {
      EXPECT_GE(series[i].coverage, series[i - 1].coverage) << c.name;
      EXPECT_GE(series[i].messages_sent, series[i - 1].messages_sent) << c.name;
      EXPECT_TRUE(std::isfinite(series[i].coverage)) << c.name;
    }
    EXPECT_GT(series.back().messages_sent, 0u) << c.name;
    EXPECT_GT(series.back().coverage, series.front().coverage) << c.name;
  }
}

TEST(RadioModels, TheSameBytesOnOneThreadAndOnThree) {
  const std::vector<RadioCase> all = cases();
  std::vector<std::string> one(all.size()), three(all.size());
  for (std::size_t i = 0; i < all.size(); ++i) one[i] = bytes_of(run(all[i]));
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> pool;
  for (int w = 0; w < 3; ++w) {
    pool.emplace_back([&] {
      for (std::size_t i = next++; i < all.size(); i = next++) three[i] = bytes_of(run(all[i]));
    });
  }
  for (std::thread& thread : pool) thread.join();
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(one[i], three[i]) << all[i].name;
}

}  // namespace
}  // namespace mcswarm
