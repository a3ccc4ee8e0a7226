// Benchmarks of the timing analysis (src/mcswarm/analysis): the closed form a predictive cohesion
// policy would evaluate in the tick loop, and whole-network analyses at points of the validation
// grid of docs/analysis.md: a light network (every node far from overload, as near the boundary
// that `--find` searches) and the paper's line at k = 1/4 and 0.5 m (two nodes near overload).
#include <benchmark/benchmark.h>

#include <vector>

#include "mcswarm/analysis/deadline_prediction.hpp"
#include "mcswarm/analysis/network_analysis.hpp"
#include "mcswarm/experiment/radio_experiment.hpp"

namespace mcswarm {
namespace {

using namespace mcswarm::analysis;

void BM_PredictedDeadlineMiss(benchmark::State& state) {
  const std::vector<double> distances = {0.4, 0.7, 1.1, 1.3, 1.8, 2.2, 2.9, 3.4, 4.1};
  const PaperLinkModel link = PaperLinkModel::with_k(0.5);
  for (auto _ : state) benchmark::DoNotOptimize(predicted_deadline_miss(distances, link));
}
BENCHMARK(BM_PredictedDeadlineMiss);

NetworkModel line(double k, double spacing) {
  NetworkModel model;
  model.pdr = DeliveryMatrix::from_positions(line_layout(10, spacing), PaperLinkModel::with_k(k));
  model.traffic = {BufferTraffic{.saturated = false, .period = Ticks(100)}, BufferTraffic{.saturated = false, .period = Ticks(100)}};
  return model;
}

void BM_AnalyseLightLine(benchmark::State& state) {
  const NetworkModel model = line(0.5, 0.15);  // the widest line meeting 80 ticks with P(miss) <= 1e-3
  for (auto _ : state) benchmark::DoNotOptimize(analyse_network(model).hi_fraction);
}
BENCHMARK(BM_AnalyseLightLine)->Unit(benchmark::kMillisecond);

void BM_AnalysePaperLineNearOverload(benchmark::State& state) {
  const NetworkModel model = line(0.25, 0.5);
  for (auto _ : state) benchmark::DoNotOptimize(analyse_network(model).hi_fraction);
}
BENCHMARK(BM_AnalysePaperLineNearOverload)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace mcswarm
