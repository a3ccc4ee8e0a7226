// Tests of `mcswarm reproduce` (apps/mcswarm/command_reproduce.cpp), the main job, on a tiny study:
// every output it promises exists, and a second start with more arenas (as `make reproduce
// ARGS="--arenas 10"` then `make reproduce`) grows the study in the same folder.
#include <algorithm>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli_runner.hpp"

namespace mcswarm::test {
namespace {

using ::testing::HasSubstr;

TEST(ReproduceCli, WritesTheStoreTheCsvTheMapsAndEveryFigure) {
  auto out = make_temp_file("reproduce");
  std::filesystem::remove(out);
  const auto first = run_mcswarm({"reproduce", "--out", out.string(), "--arenas", "1", "--duration", "3", "--jobs", "2"});
  ASSERT_EQ(first.exit_code, 0) << first.out << first.err;
  EXPECT_THAT(first.out, HasSubstr("16 runs in"));  // 4 policies x 4 k x 1 arena
  for (const char* file :
       {"results.sqlite", "csv/runs.csv", "csv/series.csv", "maps/arena.json", "maps/map_constant.csv", "maps/map_none.csv",
        "maps/map_constant.svg", "figures/fig1_maps.png", "figures/fig3_pdr.pdf", "figures/fig4_coverage_k_1-8_1-4.png",
        "figures/fig5_coverage_k_1-2_1.pdf", "figures/fig_hi_fraction.png", "figures/coverage_table.md",
        "figures/coverage_table.csv"}) {
    const auto path = out / file;
    EXPECT_TRUE(std::filesystem::exists(path) && std::filesystem::file_size(path) > 0) << file;
  }
  // A second start with more arenas, in the same folder, runs only the second arena's 16 runs
  // (the first arena's are already there), and the CSV then holds all 32.
  const auto grown = run_mcswarm({"reproduce", "--out", out.string(), "--arenas", "2", "--duration", "3", "--jobs", "2"});
  ASSERT_EQ(grown.exit_code, 0) << grown.out << grown.err;
  EXPECT_THAT(grown.out, HasSubstr("32 runs in " + (out / "results.sqlite").string() + ": 16 were already there, 16 run now"));
  const std::string runs = read_whole_file(out / "csv" / "runs.csv");
  EXPECT_EQ(std::count(runs.begin(), runs.end(), '\n'), 1 + 32);
}

}  // namespace
}  // namespace mcswarm::test
