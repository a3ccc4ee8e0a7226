// Test support for the sweep machinery (sweep, batch runner, result store, plots): a deterministic
// stand-in for the simulation and a scoped temporary directory. None of these tests needs the
// simulation: what they check is that records travel from the run function to the database and the
// CSV files without loss, duplication or reordering.
#pragma once

#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mcswarm/core/version.hpp"
#include "mcswarm/experiment/result_store.hpp"
#include "mcswarm/experiment/sweep.hpp"

namespace mcswarm::testing {

/// The axes of the paper's study in miniature: the four policies x `ks` x seeds 1..`seeds`.
inline std::vector<SweepAxis> paper_axes(std::vector<double> ks, std::int64_t seeds) {
  SweepAxis policies{"explorer.cohesion", {}};
  for (const char* policy : {"none", "constant", "half", "mixed"}) policies.values.emplace_back(std::string(policy));
  SweepAxis k{"radio.link.k", {}};
  for (const double value : ks) k.values.emplace_back(value);
  return {policies, k, SweepAxis::integers("arena.seed", 1, seeds)};
}

/// A stand-in for a run's effective config: its assignments as dotted TOML keys, one per line
/// (`explorer.cohesion = "none"`), under a fixed study table.
inline std::string synthetic_config(const RunSpec& spec) {
  std::string text = "study.name = \"synthetic\"\n";
  for (const Assignment& assignment : spec.assignments) text += assignment.key + " = " + toml_literal(assignment.value) + "\n";
  return text;
}

/// The study identity the synthetic runs belong to.
inline StudyIdentity synthetic_study(int behaviour_version = kBehaviourVersion) {
  return {"study.name = \"synthetic\"\n", behaviour_version, "test"};
}

/// `specs` with their run ids, as a study identifies them (from synthetic_config).
inline std::vector<RunSpec> identified(std::vector<RunSpec> specs, int behaviour_version = kBehaviourVersion) {
  for (RunSpec& spec : specs) spec.run_id = run_id_for(synthetic_config(spec), behaviour_version);
  return specs;
}

/// The axes' runs, identified.
inline std::vector<RunSpec> identified_sweep(const std::vector<SweepAxis>& axes) { return identified(expand_sweep(axes)); }

/// A run whose every value is a function of its spec, like a deterministic simulation's: policy,
/// k and seed come from the axes above (or "none", 1, 0 when not swept), and sample s (1-based) has
/// coverage s / (seconds + position + 1), a value with a long binary expansion that a lossy format
/// would not reproduce.
inline RunRecord synthetic_run(const RunSpec& spec, std::size_t seconds = 1200) {
  RunRecord record;
  record.spec = spec;
  const SweepValue* policy = spec.find("explorer.cohesion");
  const SweepValue* k = spec.find("radio.link.k");
  const SweepValue* seed = spec.find("arena.seed");
  record.policy = policy != nullptr ? std::get<std::string>(*policy) : "none";
  record.k = k != nullptr ? std::get<double>(*k) : 1.0;
  record.seed = seed != nullptr ? static_cast<std::uint64_t>(std::get<std::int64_t>(*seed)) : 0;
  const auto id = static_cast<double>(spec.position);
  for (std::size_t s = 1; s <= seconds; ++s) {
    const auto t = static_cast<double>(s);
    SecondSample sample;
    sample.time_s = t;
    sample.coverage = t / (static_cast<double>(seconds) + id + 1.0);
    sample.coverage_union = sample.coverage * 0.9;
    sample.hi_fraction = static_cast<double>((s * 7 + spec.position) % 11) / 10.0 * (record.k > 0.3 ? 0.9 : 0.2);
    sample.messages_sent = s * 10 + spec.position;
    sample.messages_confirmed = s * 8;
    sample.messages_expired = spec.position;
    sample.false_occupied = s % 3;
    record.series.push_back(sample);
  }
  return record;
}

/// Stores the synthetic run of `spec` (identified) in `store`; what write_run returns.
inline bool store_synthetic(ResultStore& store, const RunSpec& spec, std::size_t seconds = 1200) {
  return store.write_run(synthetic_run(spec, seconds), synthetic_config(spec));
}

/// A fresh directory under the system's temporary directory, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("mcswarm-store-test-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace mcswarm::testing
